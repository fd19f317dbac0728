find_package(benchmark REQUIRED)

# kickdyn_add_benchmark(<name> <sources...> [LIBS <libs...>])
function(kickdyn_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kickdyn::kickdyn kickdyn_warnings benchmark::benchmark ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# --- bench_trajectory (foundation issue) ---
kickdyn_add_benchmark(bench_trajectory bench_trajectory.cpp)
# --- bench_dynamics (balance estimation) ---
kickdyn_add_benchmark(bench_dynamics bench_dynamics.cpp)
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  target_include_directories(bench_dynamics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_dynamics PRIVATE ${orocos_kdl_LIBRARIES})
  target_compile_definitions(bench_dynamics PRIVATE KICKDYN_BENCH_HAS_KDL)
else()
  message(STATUS "kickdyn: orocos_kdl not found, bench_dynamics runs without its KDL comparison cases")
endif()
# --- bench_control (balance control) ---
kickdyn_add_benchmark(bench_control bench_control.cpp LIBS kickdyn_precompiled_control)
# --- bench_kinematics (engine issue) ---
kickdyn_add_benchmark(bench_kinematics bench_kinematics.cpp)
# --- bench_kick_cycle (engine issue) ---
kickdyn_add_benchmark(bench_kick_cycle bench_kick_cycle.cpp LIBS kickdyn_precompiled_engine)
