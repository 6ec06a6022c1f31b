# ganglion::devices_sim — the simulated bodies (paper rule table, quasistatic) behind devices/body.h.
add_library(ganglion_devices_sim paper_body.cc quasistatic_body.cc sim_bodies.cc)
add_library(ganglion::devices_sim ALIAS ganglion_devices_sim)
target_link_libraries(ganglion_devices_sim PUBLIC ganglion::devices ganglion::runtime PRIVATE ganglion_warnings)
set_target_properties(ganglion_devices_sim PROPERTIES OUTPUT_NAME ganglion-devices-sim EXPORT_NAME devices_sim)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
  add_subdirectory(mujoco)
endif()
