# Optional components of kickdyn, each its own target so that the core stays header-only with Eigen alone.

# kickdyn::urdf — URDF import through urdfdom (Debian liburdfdom-dev).
if(KICKDYN_WITH_URDF)
  find_package(urdfdom QUIET)
  if(urdfdom_FOUND)
    add_library(kickdyn_urdf INTERFACE)
    add_library(kickdyn::urdf ALIAS kickdyn_urdf)
    set_target_properties(kickdyn_urdf PROPERTIES EXPORT_NAME urdf)
    # urdfdom's imported target carries its include directories, TinyXML and console_bridge (all used by
    # kickdyn/urdf/urdf.hpp); naming the target keeps absolute library paths out of the exported targets.
    target_link_libraries(kickdyn_urdf INTERFACE kickdyn urdfdom::urdfdom_model)
    install(TARGETS kickdyn_urdf EXPORT kickdynUrdfTargets)
    install(EXPORT kickdynUrdfTargets NAMESPACE kickdyn:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/kickdyn)
    set(KICKDYN_HAS_URDF ON)
  else()
    message(STATUS "kickdyn: urdfdom not found, the optional kickdyn::urdf component is not built")
    set(KICKDYN_HAS_URDF OFF)
  endif()
endif()

# kickdyn::sim — the closed loop in MuJoCo (Debian libmujoco-dev; its CMake config also needs libqhull-dev).
if(KICKDYN_WITH_SIM)
  find_package(mujoco QUIET)
  if(mujoco_FOUND)
    add_library(kickdyn_sim INTERFACE)
    add_library(kickdyn::sim ALIAS kickdyn_sim)
    set_target_properties(kickdyn_sim PROPERTIES EXPORT_NAME sim)
    target_link_libraries(kickdyn_sim INTERFACE kickdyn mujoco::mujoco)
    install(TARGETS kickdyn_sim EXPORT kickdynSimTargets)
    install(EXPORT kickdynSimTargets NAMESPACE kickdyn:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/kickdyn)
    set(KICKDYN_HAS_SIM ON)
  else()
    message(STATUS "kickdyn: MuJoCo not found, the optional kickdyn::sim component is not built")
    set(KICKDYN_HAS_SIM OFF)
  endif()
endif()
