// The preview gains' DARE (float and double) and its eigen-solver checks compiled once for the test programs (CMake
// target kickdyn_test_control, which gives its users KICKDYN_EXTERN_CONTROL_DOUBLE/_FLOAT: test_control and, through
// kickdyn_test_engine, the engine's files). support/no_allocation.hpp comes first, as in every file of the programs
// that link it, so that Eigen's inline functions are the same in all of them (EIGEN_RUNTIME_NO_MALLOC, eigen_assert).
// The first file of the library's unity translation unit, so lqr_reference.cpp shares its eigen-solver.
#include "support/no_allocation.hpp"

#include "kickdyn/control/dare.hpp"
#include "kickdyn/control/preview_controller.hpp"

namespace kickdyn {

namespace dare_detail {
template bool unstableModesReachable<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&);
template double spectralRadius<Eigen::MatrixXd>(const Eigen::MatrixXd&);
}  // namespace dare_detail

template Status computePreviewGains<double>(const PreviewParameters<double>&, PreviewGains<double>&);
template Status computePreviewGains<float>(const PreviewParameters<float>&, PreviewGains<float>&);

}  // namespace kickdyn
