# One GoogleTest executable per source folder, from an explicit list of its tests/<folder>/*_test.cc files.
find_package(GTest REQUIRED)
# Every test program sits one folder below the build tree, as the apps do, so that it finds the shipped data
# at <build>/share/ganglion (runtime/data_directory.h, cmake/GanglionData.cmake).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
include(GoogleTest)

# Death tests re-execute the test binary ("threadsafe"), except in cross builds: qemu-user cannot
# exec an aarch64 binary without binfmt_misc, so there they only fork ("fast").
if(CMAKE_CROSSCOMPILING)
  set(ganglion_death_test_style fast)
else()
  set(ganglion_death_test_style threadsafe)
endif()

# ganglion_test_suite(FOLDER SOURCES FILE... LINK TARGET...): the executable ganglion_FOLDER_tests from the
# listed files of tests/FOLDER (its *_test.cc and *_support.cc), linked with the listed targets.
function(ganglion_test_suite folder)
  cmake_parse_arguments(PARSE_ARGV 1 suite "" "" "SOURCES;LINK")
  if(suite_UNPARSED_ARGUMENTS OR NOT suite_SOURCES)
    message(FATAL_ERROR "ganglion_test_suite(${folder}): expected SOURCES FILE... LINK TARGET..., got ${ARGN}")
  endif()
  list(TRANSFORM suite_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/)
  set(target ganglion_${folder}_tests)
  add_executable(${target} ${suite_SOURCES})
  target_link_libraries(${target} PRIVATE ${suite_LINK} GTest::gtest GTest::gmock GTest::gtest_main ganglion_warnings)
  target_compile_definitions(${target} PRIVATE
    GANGLION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    GANGLION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GANGLION_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GANGLION_DEATH_TEST_STYLE="${ganglion_death_test_style}")
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS ${folder})
endfunction()

ganglion_test_suite(runtime
  SOURCES
    allocation_test.cc
    auto_threads_test.cc
    bounded_file_test.cc
    check_test.cc
    checkpoint_format_test.cc
    checkpoint_validation_test.cc
    config_errors_test.cc
    config_tree_test.cc
    data_directory_test.cc
    energy_profile_test.cc
    energy_report_test.cc
    ingress_test.cc
    network_test.cc
    numerical_warnings_test.cc
    random_test.cc
    rank_checkpoint_validation_test.cc
    rank_exchange_test.cc
    recording_test.cc
    registry_test.cc
    run_folder_test.cc
    scheduler_test.cc
    stop_signals_test.cc
    tick_source_test.cc
  LINK ganglion::runtime ganglion::kernels)
if(TARGET ganglion::kernels)
  ganglion_test_suite(kernels
    SOURCES
      cuba_test.cc
      hexapod_test.cc
    LINK ganglion::kernels ganglion::runtime)
endif()
if(TARGET ganglion::devices)
  ganglion_test_suite(devices
    SOURCES
      allocation_counter_support.cc
      balance_detector_test.cc
      event_port_test.cc
      gpio_test.cc
      imu_sampler_test.cc
      in_process_i2c_bus_test.cc
      linux_i2c_bus_test.cc
      mpu6050_model_test.cc
      mpu6050_test.cc
      pca9685_model_test.cc
      pca9685_test.cc
      servo_array_test.cc
      servo_calibration_test.cc
      step_sequencer_test.cc
    LINK ganglion::devices ganglion::runtime)
endif()
if(TARGET ganglion::devices_camera)
  ganglion_test_suite(camera
    SOURCES
      camera_test.cc
      fake_frame_source_test.cc
      frame_source_test.cc
      movement_decision_test.cc
      scanline_odometry_test.cc
      synthetic_scene_support.cc
      video_file_support.cc
    LINK ganglion::devices_camera ganglion::devices ganglion::runtime)
endif()
if(TARGET ganglion::devices_mujoco)
  ganglion_test_suite(mujoco
    SOURCES
      mujoco_body_test.cc
      randomization_test.cc
    LINK ganglion::devices_mujoco ganglion::devices ganglion::kernels ganglion::runtime)
endif()
if(TARGET ganglion::cli)
  ganglion_test_suite(cli
    SOURCES
      cli_test.cc
    LINK ganglion::cli ganglion::runtime)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
if(GANGLION_WITH_MPI AND TARGET ganglion_cuba AND TARGET ganglion_run)
  add_subdirectory(mpi)
endif()
if(TARGET ganglion_energy_bench)
  ganglion_test_suite(energy
    SOURCES
      energy_json_test.cc
      energy_options_test.cc
      host_meter_test.cc
      neurobench_metrics_test.cc
      workload_counts_test.cc
    LINK ganglion_energy_bench ganglion::kernels ganglion::runtime)
endif()
if(TARGET ganglion::nir)
  # The NIR tests write their HDF5 files with Debian's python3-h5py (run.sh installs it): the system
  # python, where Debian's modules are.
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(GANGLION_PYTHON3 python3)
  ganglion_test_suite(nir
    SOURCES
      circuit_graph_test.cc
      circuit_writer_test.cc
      exact_integration_test.cc
      exporter_test.cc
      importer_test.cc
      nir_test_support.cc
      npy_test.cc
      provenance_test.cc
      run_nir_metrics_test.cc
    LINK ganglion::nir ganglion::kernels ganglion::runtime)
  target_compile_definitions(ganglion_nir_tests PRIVATE GANGLION_PYTHON3="${GANGLION_PYTHON3}")
  if(TARGET ganglion_run AND TARGET ganglion_nir_app)
    add_test(NAME nir.reference_simulation
             COMMAND ${GANGLION_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/nir/reference_test.py $<TARGET_FILE:ganglion_run>
                     ${CMAKE_CURRENT_BINARY_DIR}/nir_reference)
    set_tests_properties(nir.reference_simulation PROPERTIES LABELS nir TIMEOUT 600)
  endif()
endif()
if(TARGET ganglion::circuit)
  ganglion_test_suite(circuit
    SOURCES
      circuit_errors_test.cc
      custom_kernels_test.cc
      examples_test.cc
      loihi_lif_test.cc
      plugin_test.cc
      run_energy_metrics_test.cc
      run_folder_test.cc
      run_signal_test.cc
      stdp_test.cc
      weight_recorder_test.cc
    LINK ganglion::circuit ganglion::kernels ganglion::runtime)
  # run_folder_test.cc runs ganglion-run on hostile circuits.
  if(TARGET ganglion_run)
    ganglion_host_command(ganglion_run run_binary)
    target_compile_definitions(ganglion_circuit_tests PRIVATE GANGLION_RUN_BINARY="${run_binary}")
    add_dependencies(ganglion_circuit_tests ganglion_run)
  endif()
endif()
if(TARGET ganglion_python AND NOT CMAKE_CROSSCOMPILING)
  # The Python module's pytest suite (tests/python), with the build's module, programs and data. A cross
  # build's module is run by the package test instead, in the target's python3 under the emulator.
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME python.pytest
           COMMAND ${GANGLION_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 1800
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GANGLION_RUN=$<TARGET_FILE:ganglion_run>;GANGLION_HEXAPOD=$<TARGET_FILE:ganglion-hexapod>;GANGLION_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;GANGLION_PLUGIN=$<$<TARGET_EXISTS:izhikevich_plugin>:$<TARGET_FILE:izhikevich_plugin>>")
endif()
