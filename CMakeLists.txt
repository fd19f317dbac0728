cmake_minimum_required(VERSION 3.16)
project(kickdyn VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Online kick motions balanced by inverse dynamics (Wenk & Roefer 2014), header-only on Eigen 3.4")

set(KICKDYN_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(KICKDYN_IS_TOP_LEVEL ON)
endif()

# The 32-bit NAO V5 build (preset nao-v5-qemu, .ci/run, docs/nao.md) turns off KICKDYN_WITH_URDF (no 32-bit urdfdom
# in Debian here: test_urdf is the one test program left out), KICKDYN_BUILD_BENCHMARKS (no 32-bit Google Benchmark)
# and KICKDYN_BUILD_EXAMPLES (their CLI tests start the programs through sh, which cannot execute a 32-bit program on
# CI's machines; the emulator wraps only a test's own first command). Every other test runs there under qemu.
option(KICKDYN_BUILD_TESTS "Build the tests" ${KICKDYN_IS_TOP_LEVEL})
option(KICKDYN_BUILD_EXAMPLES "Build the example programs" ${KICKDYN_IS_TOP_LEVEL})
option(KICKDYN_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ${KICKDYN_IS_TOP_LEVEL})
option(KICKDYN_WITH_URDF "Build the optional URDF importer component kickdyn::urdf (needs urdfdom)" ON)
option(KICKDYN_WITH_SIM "Build the optional MuJoCo simulation component kickdyn::sim (needs libmujoco-dev)" ON)
option(KICKDYN_WERROR "Treat warnings as errors in kickdyn's own targets" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

# The core: include paths, C++17 and Eigen, nothing else (no -march, no EIGEN_* defines, no warning flags).
add_library(kickdyn INTERFACE)
add_library(kickdyn::kickdyn ALIAS kickdyn)
target_include_directories(kickdyn INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kickdyn INTERFACE cxx_std_17)
target_link_libraries(kickdyn INTERFACE Eigen3::Eigen)

include(CMakePackageConfigHelpers)
include(cmake/KickdynComponents.cmake)

install(TARGETS kickdyn EXPORT kickdynTargets)
install(DIRECTORY include/kickdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT kickdynTargets NAMESPACE kickdyn:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/kickdyn)
configure_package_config_file(cmake/kickdynConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/kickdynConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/kickdyn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kickdynConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kickdynConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/kickdynConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/kickdyn)

if(KICKDYN_BUILD_TESTS OR KICKDYN_BUILD_EXAMPLES OR KICKDYN_BUILD_BENCHMARKS)
  include(cmake/KickdynWarnings.cmake)
endif()
# kickdyn::precompiled_control: the preview gains' DARE for double (src/precompiled_control.cpp), about a minute of
# g++ -O2 in every program that builds a PreviewController, and the core's per-scalar members for double
# (src/precompiled_core.cpp: Model's constructor, the ZMP derivatives, the LQR balancer, the estimators); linking it
# gives KICKDYN_EXTERN_CONTROL_DOUBLE and KICKDYN_EXTERN_CORE_DOUBLE.
add_library(kickdyn_precompiled_control STATIC EXCLUDE_FROM_ALL src/precompiled_control.cpp src/precompiled_core.cpp)
add_library(kickdyn::precompiled_control ALIAS kickdyn_precompiled_control)
target_link_libraries(kickdyn_precompiled_control PUBLIC kickdyn)
target_compile_definitions(kickdyn_precompiled_control PUBLIC KICKDYN_EXTERN_CONTROL_DOUBLE KICKDYN_EXTERN_CORE_DOUBLE)
if(TARGET kickdyn_warnings)
  target_link_libraries(kickdyn_precompiled_control PRIVATE kickdyn_warnings)
endif()
# kickdyn::precompiled_engine — the kick engine for double compiled once (src/precompiled_engine.cpp), for programs
# that would each spend about 3 minutes of g++ -O2 on it; linking the target gives them KICKDYN_EXTERN_ENGINE_DOUBLE
# (kick_engine.hpp). Built only for a program that links it: here nao_kick, nao_kick_sim, bench_kick_cycle and
# test_sim, not the test programs with allocation proofs (every one of their files must see EIGEN_RUNTIME_NO_MALLOC,
# tests/support/no_allocation.hpp). docs/integration.md ("Compile time") shows the same for a motion framework.
add_library(kickdyn_precompiled_engine STATIC EXCLUDE_FROM_ALL src/precompiled_engine.cpp)
add_library(kickdyn::precompiled_engine ALIAS kickdyn_precompiled_engine)
target_link_libraries(kickdyn_precompiled_engine PUBLIC kickdyn kickdyn_precompiled_control)
target_compile_definitions(kickdyn_precompiled_engine PUBLIC KICKDYN_EXTERN_ENGINE_DOUBLE)
if(TARGET kickdyn_warnings)
  target_link_libraries(kickdyn_precompiled_engine PRIVATE kickdyn_warnings)
endif()

if(KICKDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KICKDYN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KICKDYN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
