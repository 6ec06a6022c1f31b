# One GoogleTest executable per source folder; test files are tests/<folder>/*_test.cc.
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

function(ganglion_test_suite folder)
  file(GLOB suite_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_support.cc)
  if(NOT suite_sources)
    return()
  endif()
  set(target ganglion_${folder}_tests)
  add_executable(${target} ${suite_sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main ganglion_warnings)
  target_compile_definitions(${target} PRIVATE
    GANGLION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    GANGLION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GANGLION_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GANGLION_DEATH_TEST_STYLE="${ganglion_death_test_style}")
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       PROPERTIES LABELS ${folder})
endfunction()

ganglion_test_suite(runtime ganglion::runtime ganglion::kernels)
if(TARGET ganglion::kernels)
  ganglion_test_suite(kernels ganglion::kernels ganglion::runtime)
endif()
if(TARGET ganglion::devices)
  ganglion_test_suite(devices ganglion::devices ganglion::runtime)
endif()
if(TARGET ganglion::devices_camera)
  ganglion_test_suite(camera ganglion::devices_camera ganglion::devices ganglion::runtime)
endif()
if(TARGET ganglion::devices_mujoco)
  ganglion_test_suite(mujoco ganglion::devices_mujoco ganglion::devices ganglion::kernels ganglion::runtime)
endif()
if(TARGET ganglion::cli)
  ganglion_test_suite(cli ganglion::cli ganglion::runtime)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
if(GANGLION_WITH_MPI AND TARGET ganglion_cuba AND TARGET ganglion_run)
  add_subdirectory(mpi)
endif()
if(TARGET ganglion_energy_bench)
  ganglion_test_suite(energy ganglion_energy_bench ganglion::kernels ganglion::runtime)
endif()
if(TARGET ganglion::nir)
  # The NIR tests write their HDF5 files with Debian's python3-h5py (run.sh installs it): the system
  # python, where Debian's modules are.
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(GANGLION_PYTHON3 python3)
  ganglion_test_suite(nir ganglion::nir ganglion::kernels ganglion::runtime)
  target_compile_definitions(ganglion_nir_tests PRIVATE GANGLION_PYTHON3="${GANGLION_PYTHON3}")
  if(TARGET ganglion_run AND TARGET ganglion_nir_app)
    add_test(NAME nir.reference_simulation
             COMMAND ${GANGLION_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/nir/reference_test.py $<TARGET_FILE:ganglion_run>
                     ${CMAKE_CURRENT_BINARY_DIR}/nir_reference)
    set_tests_properties(nir.reference_simulation PROPERTIES LABELS nir TIMEOUT 600)
  endif()
endif()
if(TARGET ganglion::circuit)
  ganglion_test_suite(circuit ganglion::circuit ganglion::kernels ganglion::runtime)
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
