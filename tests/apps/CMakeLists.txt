# Tests of the hexapod app and the simulated bodies, and of ganglion-run's checkpoints: one GoogleTest executable over the tests/apps files listed.
if(NOT TARGET ganglion_hexapod_app OR NOT TARGET ganglion::devices_sim)
  return()
endif()
add_executable(ganglion_apps_tests
  dashboard_test.cc
  hexapod_checkpoint_test.cc
  hexapod_circuit_test.cc
  hexapod_mujoco_test.cc
  hexapod_replay_files_test.cc
  hexapod_signal_test.cc
  hexapod_test.cc
  resume_fuzz_seeds_test.cc
  robot_test.cc
  run_checkpoint_test.cc
)
target_link_libraries(ganglion_apps_tests PRIVATE ganglion_hexapod_app ganglion::devices_sim ganglion::kernels
  ganglion::runtime GTest::gtest GTest::gtest_main ganglion_warnings)
# The tests start the program themselves (through the emulator in a cross build: cmake/GanglionEmulator.cmake).
ganglion_host_command(ganglion-hexapod hexapod_binary)
ganglion_host_command(ganglion_run run_binary)  # the dashboard test runs circuits with --serve
target_compile_definitions(ganglion_apps_tests PRIVATE GANGLION_HEXAPOD_BINARY="${hexapod_binary}"
  GANGLION_RUN_BINARY="${run_binary}" GANGLION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# hexapod_mujoco_test.cc reads the recorded frames and video back (OpenCV, through the MuJoCo target).
if(TARGET ganglion::devices_mujoco)
  target_link_libraries(ganglion_apps_tests PRIVATE ganglion::devices_mujoco)
  target_compile_definitions(ganglion_apps_tests PRIVATE GANGLION_HAVE_MUJOCO=1)
endif()
# hexapod_circuit_test.cc runs a circuit that includes a NIR graph when the build reads them.
if(TARGET ganglion::nir)
  target_compile_definitions(ganglion_apps_tests PRIVATE GANGLION_HAVE_NIR=1)
endif()
# The tests run the program itself (exit codes, kill and resume).
add_dependencies(ganglion_apps_tests ganglion-hexapod ganglion_run)
gtest_discover_tests(ganglion_apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES LABELS apps)
# GCC 12's false positive inside Boost.Asio's epoll reactor (the dashboard test's Beast client).
set_source_files_properties(dashboard_test.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
