find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main for every test executable, compiled once. Without optimisation: it is Catch2's runner only (no test
# code), and -O1/-O2 cost it 25-40 CPU s per build for nothing the tests need (the sanitizers stay on).
add_library(kickdyn_test_main OBJECT support/catch_main.cpp)
target_link_libraries(kickdyn_test_main PUBLIC Catch2::Catch2)
target_compile_features(kickdyn_test_main PUBLIC cxx_std_17)
target_compile_options(kickdyn_test_main PRIVATE -O0)

# Counting global operator new/delete, linked into every test executable (see support/allocation_counter.hpp).
add_library(kickdyn_test_support OBJECT support/allocation_counter.cpp)
target_link_libraries(kickdyn_test_support PUBLIC kickdyn::kickdyn)

# kickdyn_add_test(<name> <sources...> [LIBS <libs...>]): one test program, its Catch2 cases discovered into ctest
# as "<name>:<case>". A program of several sources is compiled as ONE unity translation unit: the files of one area
# instantiate the same heavy templates (models, the DARE, the engine) and the allocation proofs call exactly the
# functions the other files test, so one instantiation serves them all (the tests compile in about 40 % of the
# time of one program per file, docs/benchmarks.md). The first source must be the one that includes support/no_allocation.hpp first, if any
# (it must precede every Eigen include of the unity file; the header stops the build otherwise).
function(kickdyn_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kickdyn::kickdyn kickdyn_warnings kickdyn_test_main kickdyn_test_support
    Catch2::Catch2 ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH UNITY_BUILD_BATCH_SIZE 0)
  # One label per program ("unit" unless given): catch_discover_tests would split a list into separate properties.
  set(label unit)
  if(ARG_LABELS)
    set(label ${ARG_LABELS})
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS ${label})
endfunction()

# Alone: each defines something before its first Eigen include (the allocation hooks, an Eigen plugin).
kickdyn_add_test(test_config test_config.cpp)
kickdyn_add_test(test_eigen_plugin test_eigen_plugin.cpp)

# --- trajectory and kick (foundation issue) ---
kickdyn_add_test(test_trajectory test_trajectory_allocation.cpp test_bezier.cpp test_clamped_bspline.cpp
  test_centripetal_timing.cpp test_kick_foot_trajectory.cpp test_nao_kick_geometry.cpp)
# --- spatial algebra, model, dynamics (balance estimation) ---
kickdyn_add_test(test_dynamics test_dynamics_allocation.cpp test_spatial.cpp test_model.cpp test_ground_wrench.cpp
  test_zmp_derivatives.cpp test_nao_dynamics.cpp test_nao_model.cpp LIBS kickdyn_test_control)
# The joint-frame kinds and sinCosPair of the body-frame wrench pass (a file of its own: test_dynamics is shared).
kickdyn_add_test(test_joint_frame_kinds test_joint_frame_kinds.cpp)
if(KICKDYN_HAS_URDF)
  kickdyn_add_test(test_urdf test_urdf.cpp LIBS kickdyn::urdf)
endif()
# --- control (balance control) ---
# The preview gains' DARE (float, double), its eigen-solver checks and the control tests' reference solutions compiled
# once, in one unity file (support/control_instance.cpp first: support/no_allocation.hpp before Eigen), for
# test_control and the engine's files: they take them through KICKDYN_EXTERN_CONTROL_DOUBLE/_FLOAT (extern template,
# control/dare.hpp, control/preview_controller.hpp), about a minute of g++ -O2 less in each.
# The same library holds, in a file of its own (support/core_instance.cpp, outside the unity file so that the two
# compile in parallel), the core's per-scalar members for float and double: Model's constructor, the ZMP derivatives,
# the LQR balancer and the estimators, taken by every program that links it through KICKDYN_EXTERN_CORE_DOUBLE/_FLOAT
# (test_dynamics and test_estimation too).
add_library(kickdyn_test_control STATIC EXCLUDE_FROM_ALL support/control_instance.cpp support/lqr_reference.cpp
  support/core_instance.cpp)
target_link_libraries(kickdyn_test_control PUBLIC kickdyn::kickdyn PRIVATE kickdyn_warnings Catch2::Catch2)
target_include_directories(kickdyn_test_control PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kickdyn_test_control INTERFACE KICKDYN_EXTERN_CONTROL_DOUBLE KICKDYN_EXTERN_CONTROL_FLOAT
  KICKDYN_EXTERN_CORE_DOUBLE KICKDYN_EXTERN_CORE_FLOAT)
set_target_properties(kickdyn_test_control PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH UNITY_BUILD_BATCH_SIZE 0)
set_source_files_properties(support/core_instance.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
kickdyn_add_test(test_control test_control_allocation.cpp test_dare.cpp test_finite_horizon_lqr.cpp
  test_preview_controller.cpp test_zmp_lqr_balancer.cpp test_zmp_lqr_balancer_nao.cpp LIBS kickdyn_test_control)
# --- estimation (engine issue) ---
kickdyn_add_test(test_estimation test_estimation_allocation.cpp test_kalman_filter.cpp
  test_joint_motion_estimator.cpp test_support_leg_joint_motion_estimator.cpp LIBS kickdyn_test_control)
# --- kinematics and the engine (engine issue): the engine runs the leg and COM IK ---
# KickEngine<float> and <double> compiled once each, in a file of their own (support/engine_instance_*.cpp, with
# support/no_allocation.hpp first like every file of test_engine): the two build in parallel with the rest, and
# test_engine takes them through KICKDYN_EXTERN_ENGINE_DOUBLE/_FLOAT (extern template, kick_engine.hpp).
add_library(kickdyn_test_engine STATIC EXCLUDE_FROM_ALL support/engine_instance_double.cpp
  support/engine_instance_float.cpp)
target_link_libraries(kickdyn_test_engine PUBLIC kickdyn::kickdyn kickdyn_test_control PRIVATE kickdyn_warnings)
target_include_directories(kickdyn_test_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kickdyn_test_engine INTERFACE KICKDYN_EXTERN_ENGINE_DOUBLE KICKDYN_EXTERN_ENGINE_FLOAT)
kickdyn_add_test(test_engine test_engine_allocation.cpp test_kinematics_allocation.cpp test_nao_leg_ik.cpp
  test_com_ik.cpp test_kick_engine.cpp test_kick_engine_estimation.cpp test_kick_set_down.cpp LIBS kickdyn_test_engine)
# --- simulation (closed loop in MuJoCo): label "sim" ---
if(KICKDYN_HAS_SIM)
  kickdyn_add_test(test_sim test_sim.cpp test_sim_matrix.cpp LIBS kickdyn::sim kickdyn_precompiled_engine LABELS sim)
endif()

# The sanitizer preset (CMakePresets.json) compiles the test targets named in KICKDYN_SANITIZE_O0_TARGETS at -O0
# instead of its -O1 (ASan, UBSan and assertions stay on; every other build leaves the list empty): clang ASan+UBSan
# compiles test_dynamics at -O0 in about half the CPU time (60-70 s less) for about 10 s more of tests. The others
# stay at -O1: test_control would save as much compilation but its balancer tests take about 50 s more in CI, and
# test_trajectory, test_estimation, test_engine and the instance libraries run their brute-force sampling, the
# balancer and the engine 7-16x slower without inlining (docs/benchmarks.md, "Build and CI time", eleventh session).
set(KICKDYN_SANITIZE_O0_TARGETS "" CACHE STRING "Test targets compiled at -O0 (set by the sanitize preset)")
foreach(target IN LISTS KICKDYN_SANITIZE_O0_TARGETS)
  if(TARGET ${target})
    target_compile_options(${target} PRIVATE -O0)
  else()
    message(WARNING "KICKDYN_SANITIZE_O0_TARGETS names '${target}', which is no test target")
  endif()
endforeach()
