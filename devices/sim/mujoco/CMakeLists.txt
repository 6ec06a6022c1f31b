# ganglion::devices_mujoco — the `mujoco` body: a RaspClaws model in MuJoCo 2.2.2 driven through the robot's
# own drivers (devices/robot_body.h) over the in-process I2C bus, with OSMesa offscreen rendering for the
# camera when libosmesa6-dev is there. Optional: without MuJoCo the build leaves it out and says so.
if(NOT GANGLION_WITH_MUJOCO)
  ganglion_left_out("MuJoCo body (GANGLION_WITH_MUJOCO is OFF)")
  return()
endif()
# Debian's mujocoConfig.cmake names /usr/include/libqhull_r/, which libmujoco-dev does not install, so the
# imported target is unusable; find the header and library directly.
find_path(GANGLION_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(GANGLION_MUJOCO_LIBRARY mujoco)
if(NOT GANGLION_MUJOCO_INCLUDE_DIR OR NOT GANGLION_MUJOCO_LIBRARY)
  ganglion_left_out("MuJoCo body (libmujoco-dev not found)")
  return()
endif()
set(mujoco_library ${GANGLION_MUJOCO_LIBRARY})
if(NOT TARGET ganglion::devices_camera OR NOT TARGET ganglion::devices_robot)
  ganglion_left_out("MuJoCo body (it needs the camera target, OpenCV, and the robot body)")
  return()
endif()

find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(GANGLION_OSMESA IMPORTED_TARGET osmesa)
endif()

add_library(ganglion_devices_mujoco
  mujoco_body.cc
  mujoco_world.cc
  offscreen_renderer.cc
  randomization.cc
  raspclaws_plant.cc
  reference_gaits.cc
  sim_clock.cc)
add_library(ganglion::devices_mujoco ALIAS ganglion_devices_mujoco)
target_include_directories(ganglion_devices_mujoco PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(ganglion_devices_mujoco
  PUBLIC ganglion::devices_robot ganglion::devices ganglion::devices_camera ganglion::devices_sim ganglion::runtime
         ${mujoco_library}
  PRIVATE ganglion_warnings)
ganglion_shipped_data(mujoco/raspclaws.xml ${CMAKE_CURRENT_SOURCE_DIR}/raspclaws.xml)
if(GANGLION_OSMESA_FOUND)
  target_link_libraries(ganglion_devices_mujoco PRIVATE PkgConfig::GANGLION_OSMESA)
  target_compile_definitions(ganglion_devices_mujoco PUBLIC GANGLION_HAVE_OSMESA=1)
else()
  ganglion_left_out("MuJoCo camera rendering (OSMesa not found: the mujoco body uses its pose camera)")
  target_compile_definitions(ganglion_devices_mujoco PUBLIC GANGLION_HAVE_OSMESA=0)
endif()
set_target_properties(ganglion_devices_mujoco PROPERTIES OUTPUT_NAME ganglion-devices-mujoco EXPORT_NAME devices_mujoco)
