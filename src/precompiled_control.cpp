// The preview gains' DARE and its eigen-solver checks compiled once for kickdyn's own programs (CMake target
// kickdyn::precompiled_control; the programs that link it see KICKDYN_EXTERN_CONTROL_DOUBLE and compile none of it
// again: about a minute of g++ -O2 each, docs/benchmarks.md "Build and CI time").
#include "kickdyn/control/dare.hpp"
#include "kickdyn/control/preview_controller.hpp"

namespace kickdyn {

namespace dare_detail {
template bool unstableModesReachable<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&);
template double spectralRadius<Eigen::MatrixXd>(const Eigen::MatrixXd&);
}  // namespace dare_detail

template Status computePreviewGains<double>(const PreviewParameters<double>&, PreviewGains<double>&);

}  // namespace kickdyn
