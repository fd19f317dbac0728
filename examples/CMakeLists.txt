find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# kickdyn_add_example(<name> <sources...> [LIBS <libs...>])
function(kickdyn_add_example name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kickdyn::kickdyn kickdyn_warnings CLI11::CLI11 nlohmann_json::nlohmann_json
    ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# kickdyn_add_cli_test(<name> <regex or ""> <command...>): runs an example in ctest; passes on exit 0 and, when given,
# output matching the regex.
function(kickdyn_add_cli_test name regex)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "cli")
  if(regex)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
  endif()
endfunction()

# --- kick_trajectory (foundation issue) ---
# --- zmp_eval (balance estimation) ---
# --- preview_control (balance control) ---
