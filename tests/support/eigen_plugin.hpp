// An Eigen MatrixBase plugin as teams define them (B-Human's MathBase does the same): it adds members to every
// Eigen expression and must keep working when kickdyn is included afterwards.
inline Scalar squaredNormPlugin() const { return derived().squaredNorm(); }
