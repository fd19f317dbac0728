find_package(benchmark REQUIRED)

# kickdyn_add_benchmark(<name> <sources...> [LIBS <libs...>])
function(kickdyn_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kickdyn::kickdyn kickdyn_warnings benchmark::benchmark ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# --- bench_trajectory (foundation issue) ---
# --- bench_dynamics (balance estimation) ---
# --- bench_control (balance control) ---
