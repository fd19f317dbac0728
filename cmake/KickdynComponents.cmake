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
