// A team's program using kickdyn: only the umbrella header and the kickdyn::kickdyn target.
#include <kickdyn/kickdyn.hpp>

#include <cstdio>

int main() {
  std::printf("kickdyn %d.%d.%d: %s\n", KICKDYN_VERSION_MAJOR, KICKDYN_VERSION_MINOR, KICKDYN_VERSION_PATCH,
              kickdyn::statusName(kickdyn::Status::Ok).data());
  return 0;
}
