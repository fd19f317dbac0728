# Warning flags for kickdyn's own tests, examples and benchmarks (never put on the kickdyn interface target).
add_library(kickdyn_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kickdyn_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion)
  if(KICKDYN_WERROR)
    target_compile_options(kickdyn_warnings INTERFACE -Werror)
  endif()
endif()
