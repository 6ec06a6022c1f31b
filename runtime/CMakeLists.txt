# ganglion::runtime — scheduler, cores, spike queues, network storage, tick sources, event ingress,
# energy ledger, profiles and workload metrics, recording, checkpoints, bounded and located file reading.
# Knows nothing of hexapods, I2C or OpenCV.
find_package(yaml-cpp REQUIRED)
add_library(ganglion_runtime
  atomic_file.cc
  bounded_file.cc
  check.cc
  checkpoint_format.cc
  config_tree.cc
  data_directory.cc
  energy_profile.cc
  energy_report.cc
  ingress.cc
  network.cc
  recording.cc
  registry.cc
  run_folder.cc
  simulator.cc
  stop_signals.cc
  tick_source.cc
  workload_metrics.cc
)
add_library(ganglion::runtime ALIAS ganglion_runtime)
target_include_directories(ganglion_runtime PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ganglion>)
target_link_libraries(ganglion_runtime
  PUBLIC Boost::headers nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE yaml-cpp $<BUILD_INTERFACE:ganglion_warnings>)
# Shipped data is found relative to the running program (runtime/data_directory.h): no path is compiled in.
ganglion_shipped_data(profiles ${CMAKE_CURRENT_SOURCE_DIR}/profiles)
set_target_properties(ganglion_runtime PROPERTIES OUTPUT_NAME ganglion-runtime EXPORT_NAME runtime)
install(DIRECTORY profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ganglion/profiles FILES_MATCHING PATTERN "*.json")
