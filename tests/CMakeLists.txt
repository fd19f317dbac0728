find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main for every test executable, compiled once.
add_library(kickdyn_test_main OBJECT support/catch_main.cpp)
target_link_libraries(kickdyn_test_main PUBLIC Catch2::Catch2)
target_compile_features(kickdyn_test_main PUBLIC cxx_std_17)

# Counting global operator new/delete, linked into every test executable (see support/allocation_counter.hpp).
add_library(kickdyn_test_support OBJECT support/allocation_counter.cpp)
target_link_libraries(kickdyn_test_support PUBLIC kickdyn::kickdyn)

# kickdyn_add_test(<name> <sources...> [LIBS <libs...>]): one executable, its Catch2 cases discovered into ctest.
function(kickdyn_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kickdyn::kickdyn kickdyn_warnings kickdyn_test_main kickdyn_test_support
    Catch2::Catch2 ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS "unit;${ARG_LABELS}")
endfunction()

kickdyn_add_test(test_config test_config.cpp)
kickdyn_add_test(test_eigen_plugin test_eigen_plugin.cpp)

# --- trajectory and kick (foundation issue) ---
kickdyn_add_test(test_bezier test_bezier.cpp)
kickdyn_add_test(test_clamped_bspline test_clamped_bspline.cpp)
kickdyn_add_test(test_centripetal_timing test_centripetal_timing.cpp)
kickdyn_add_test(test_kick_foot_trajectory test_kick_foot_trajectory.cpp)
kickdyn_add_test(test_nao_kick_geometry test_nao_kick_geometry.cpp)
kickdyn_add_test(test_trajectory_allocation test_trajectory_allocation.cpp)
# --- spatial algebra, model, dynamics (balance estimation) ---
kickdyn_add_test(test_spatial test_spatial.cpp)
kickdyn_add_test(test_model test_model.cpp)
kickdyn_add_test(test_ground_wrench test_ground_wrench.cpp)
kickdyn_add_test(test_zmp_derivatives test_zmp_derivatives.cpp)
kickdyn_add_test(test_dynamics_allocation test_dynamics_allocation.cpp)
kickdyn_add_test(test_nao_dynamics test_nao_dynamics.cpp)
kickdyn_add_test(test_nao_model test_nao_model.cpp)
if(KICKDYN_HAS_URDF)
  kickdyn_add_test(test_urdf test_urdf.cpp LIBS kickdyn::urdf)
endif()
# --- control (balance control) ---
kickdyn_add_test(test_dare test_dare.cpp)
kickdyn_add_test(test_finite_horizon_lqr test_finite_horizon_lqr.cpp)
kickdyn_add_test(test_preview_controller test_preview_controller.cpp)
kickdyn_add_test(test_zmp_lqr_balancer test_zmp_lqr_balancer.cpp)
kickdyn_add_test(test_control_allocation test_control_allocation.cpp)
kickdyn_add_test(test_zmp_lqr_balancer_nao test_zmp_lqr_balancer_nao.cpp)
# --- kinematics (engine issue) ---
kickdyn_add_test(test_nao_leg_ik test_nao_leg_ik.cpp)
kickdyn_add_test(test_com_ik test_com_ik.cpp)
kickdyn_add_test(test_kinematics_allocation test_kinematics_allocation.cpp)
# --- estimation (engine issue) ---
kickdyn_add_test(test_kalman_filter test_kalman_filter.cpp)
kickdyn_add_test(test_joint_motion_estimator test_joint_motion_estimator.cpp)
kickdyn_add_test(test_estimation_allocation test_estimation_allocation.cpp)
# --- engine (engine issue) ---
kickdyn_add_test(test_engine_allocation test_engine_allocation.cpp)
kickdyn_add_test(test_kick_engine test_kick_engine.cpp)
