// The kick engine and its plant run for double, compiled once for kickdyn's own programs (CMake target
// kickdyn::precompiled_engine; the programs that link it see KICKDYN_EXTERN_ENGINE_DOUBLE and compile neither again).
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/kick_run.hpp"

namespace kickdyn {

template class KickEngine<double>;
template KickRunSummary<double> runKick(KickEngine<double>&, unsigned, KickRunLog<double>*, SensorTamper<double>);

}  // namespace kickdyn
