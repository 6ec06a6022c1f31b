cmake_minimum_required(VERSION 3.25)
project(ganglion VERSION 0.1.0 LANGUAGES CXX)

# The top level only orchestrates: options, shared settings, one subdirectory per folder.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# __FILE__ (GANGLION_CHECK's messages) and debug info name source files relative to the source tree, so no
# program holds a path of the build machine (tests/install/deb_package_test.sh checks the package for one).
add_compile_options("-ffile-prefix-map=${CMAKE_SOURCE_DIR}/=")
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(GANGLION_WITH_OPENCV "Camera and visual odometry (OpenCV)" ON)
option(GANGLION_WITH_GPIOD "GPIO through libgpiod 1.6" ON)
option(GANGLION_WITH_MUJOCO "MuJoCo physics body" ON)
option(GANGLION_BUILD_TESTS "GoogleTest suites" ON)
option(GANGLION_BUILD_BENCH "Google Benchmark suites" ON)
option(GANGLION_BUILD_FUZZ "libFuzzer targets (clang; the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GanglionWarnings)
include(GanglionEmulator)
include(GanglionManPages)   # ganglion_man_page(): section 1 pages made from --help by help2man
include(GanglionProgramTests)  # ganglion_exit_test(): a program's exit code and what it prints
include(GNUInstallDirs)
include(GanglionData)      # ganglion_shipped_data(): data found at run time, in the build tree as installed

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # linked only by the targets that include it
find_package(nlohmann_json 3.11 REQUIRED)

# MPI across processes (docs/scaling.md): on where Debian's Open MPI (libopenmpi-dev) is found. A cross build
# does not look: the host's mpicc would name the host's libraries.
if(NOT CMAKE_CROSSCOMPILING)
  enable_language(C)  # FindMPI's C component checks mpi.h with the C compiler
  find_package(MPI COMPONENTS C QUIET)
endif()
if(MPI_C_FOUND)
  set(ganglion_mpi_default ON)
else()
  set(ganglion_mpi_default OFF)
endif()
option(GANGLION_WITH_MPI "Simulate one network on several processes with MPI (mpirun, srun)" ${ganglion_mpi_default})
if(GANGLION_WITH_MPI)
  find_package(MPI COMPONENTS C REQUIRED)
else()
  ganglion_left_out("MPI across processes (GANGLION_WITH_MPI off, or no libopenmpi-dev)")
endif()

add_subdirectory(runtime)
add_subdirectory(runtime/mpi)
foreach(dir kernels devices apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# The Python module, where Debian's pybind11 (pybind11-dev, python3-dev) is installed.
option(GANGLION_WITH_PYTHON "The ganglion Python module (pybind11)" ON)
if(GANGLION_WITH_PYTHON AND TARGET ganglion::hexapod_app)
  if(CMAKE_CROSSCOMPILING)
    include(GanglionCrossPython)  # the target's Python headers and module suffix, from the sysroot
  elseif(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    # Debian's python3, where python3-numpy and the package's dist-packages path are (not a pyenv or venv one).
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    ganglion_left_out("the Python module (no pybind11: pybind11-dev, python3-dev)")
  endif()
endif()
if(GANGLION_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(GANGLION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GANGLION_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# What optional parts this build left out, said once at configure time.
get_property(ganglion_left_out GLOBAL PROPERTY GANGLION_LEFT_OUT)
if(ganglion_left_out)
  message(STATUS "ganglion: left out of this build: ${ganglion_left_out}")
endif()

# Plug-ins are shared libraries that link ganglion's static libraries, and so is the Python module (which
# also links the hexapod loop and its bodies), so those are built PIC.
foreach(lib ganglion_runtime ganglion_kernels ganglion_circuit ganglion_nir ganglion_devices ganglion_devices_sim
            ganglion_devices_robot ganglion_devices_camera ganglion_devices_mujoco ganglion_hexapod_app)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/izhikevich_plugin/CMakeLists.txt)
  set(IZHIKEVICH_PLUGIN_WRONG_VERSION ON)
  add_subdirectory(examples/izhikevich_plugin)
endif()
if(TARGET ganglion_circuit_tests AND TARGET izhikevich_plugin)
  add_dependencies(ganglion_circuit_tests izhikevich_plugin izhikevich_plugin_wrong_version)
endif()
if(TARGET ganglion_energy_tests AND TARGET izhikevich_plugin AND TARGET ganglion::circuit)
  add_dependencies(ganglion_energy_tests izhikevich_plugin)
endif()

include(GanglionInstall)     # install rules, the CMake package and its out-of-tree test
include(GanglionDebPackage)  # CPack: the Debian package and its test
