cmake_minimum_required(VERSION 3.25)
project(ganglion VERSION 0.1.0 LANGUAGES CXX)

# The top level only orchestrates: options, shared settings, one subdirectory per folder.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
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

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GanglionWarnings)
include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

set(GANGLION_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(runtime)
foreach(dir kernels devices apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(GANGLION_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(GANGLION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# What optional parts this build left out, said once at configure time.
get_property(ganglion_left_out GLOBAL PROPERTY GANGLION_LEFT_OUT)
if(ganglion_left_out)
  message(STATUS "ganglion: left out of this build: ${ganglion_left_out}")
endif()

# ---- plug-ins, install and export (issue 6) ------------------------------------------------------
# Plug-ins are shared libraries that link ganglion's static libraries, so those are built PIC.
foreach(lib ganglion_runtime ganglion_kernels ganglion_circuit)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/izhikevich_plugin/CMakeLists.txt)
  set(IZHIKEVICH_PLUGIN_WRONG_VERSION ON)
  add_subdirectory(examples/izhikevich_plugin)
endif()

include(CMakePackageConfigHelpers)
set(ganglion_export_targets ganglion_runtime ganglion_warnings)
foreach(lib ganglion_kernels ganglion_circuit)
  if(TARGET ${lib})
    list(APPEND ganglion_export_targets ${lib})
  endif()
endforeach()
install(TARGETS ${ganglion_export_targets} EXPORT ganglionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ganglion)
foreach(dir runtime kernels)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ganglion/${dir} COMPONENT development FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY runtime/profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ganglion/profiles COMPONENT development FILES_MATCHING PATTERN "*.json")
install(EXPORT ganglionTargets NAMESPACE ganglion:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ganglion
        COMPONENT development)
configure_package_config_file(cmake/ganglionConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ganglionConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ganglion)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ganglionConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ganglionConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ganglionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ganglion COMPONENT development)
# The out-of-tree build compiles a plug-in for the host and runs ganglion-run directly: native builds only.
if(GANGLION_BUILD_TESTS AND TARGET ganglion_run AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME ganglion.find_package_out_of_tree
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/find_package_test.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:ganglion_run>)
  set_tests_properties(ganglion.find_package_out_of_tree PROPERTIES LABELS install TIMEOUT 900)
endif()
if(TARGET ganglion_circuit_tests AND TARGET izhikevich_plugin)
  add_dependencies(ganglion_circuit_tests izhikevich_plugin izhikevich_plugin_wrong_version)
endif()
if(TARGET ganglion_energy_tests AND TARGET izhikevich_plugin AND TARGET ganglion::circuit)
  add_dependencies(ganglion_energy_tests izhikevich_plugin)
endif()

# ---- Debian package (issue 4): `cpack -G DEB` in a build folder → ganglion_<version>_<arch>.deb ---------------
# One package with the programs, the robot's default configs in /etc/ganglion (conffiles), the docs and the
# ganglion-hexapod systemd unit, installed disabled (no maintainer scripts). It holds the install component
# "Unspecified" (the apps' install rules and apps/hexapod's configs), not the "development" headers and
# static libraries above. Architecture from the compiler's target, so the aarch64 preset makes an arm64 package.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(ganglion_deb_architecture arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(ganglion_deb_architecture amd64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(ganglion_deb_architecture armhf)
else()
  set(ganglion_deb_architecture ${CMAKE_SYSTEM_PROCESSOR})
endif()
# Runtime dependencies by their Debian 12 / Pi OS bookworm names (dpkg-shlibdeps cannot see a cross build).
set(ganglion_deb_depends "libc6 (>= 2.36)" "libstdc++6 (>= 12)" "libgcc-s1")
# (The imported targets of yaml-cpp, libgpiod and OSMesa are scoped to their folders: ask the ganglion targets.)
if(TARGET ganglion_devices)
  list(APPEND ganglion_deb_depends libyaml-cpp0.7)
  get_target_property(ganglion_devices_definitions ganglion_devices INTERFACE_COMPILE_DEFINITIONS)
  if("GANGLION_HAVE_GPIOD=1" IN_LIST ganglion_devices_definitions)
    list(APPEND ganglion_deb_depends "libgpiod2 (>= 1.6)" "libgpiod2 (<< 2)")
  endif()
endif()
if(TARGET ganglion::devices_camera)
  list(APPEND ganglion_deb_depends libopencv-core406 libopencv-imgproc406 libopencv-videoio406 libopencv-imgcodecs406)
endif()
if(TARGET ganglion::devices_mujoco)
  list(APPEND ganglion_deb_depends libmujoco2.2.2)
  get_target_property(ganglion_mujoco_definitions ganglion_devices_mujoco INTERFACE_COMPILE_DEFINITIONS)
  if("GANGLION_HAVE_OSMESA=1" IN_LIST ganglion_mujoco_definitions)
    list(APPEND ganglion_deb_depends libosmesa6)
  endif()
endif()
list(JOIN ganglion_deb_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ganglion)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "ganglion maintainers <ganglion@example.org>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ganglion maintainers <ganglion@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "neuromorphic runtime; a spiking CPG that learns to walk on a RaspClaws hexapod")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Event-driven spiking-neuron runtime with energy accounting (ganglion-energy, ganglion-run) and the\n hexapod app (ganglion-hexapod) that drives an Adeept RaspClaws from a Raspberry Pi. The\n ganglion-hexapod.service unit is installed disabled.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${ganglion_deb_architecture})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_CMAKE_PROJECTS "${CMAKE_BINARY_DIR};ganglion;Unspecified;/")
set(ganglion_deb_conffiles ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles)
file(WRITE ${ganglion_deb_conffiles} "/etc/ganglion/robot.yaml\n/etc/ganglion/raspclaws_calibration.yaml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${ganglion_deb_conffiles})
include(CPack)
if(GANGLION_BUILD_TESTS AND TARGET ganglion-hexapod AND TARGET ganglion::devices_robot)
  add_test(NAME ganglion.deb_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/deb_package_test.sh ${CMAKE_BINARY_DIR}
                   ${ganglion_deb_architecture})
  set_tests_properties(ganglion.deb_package PROPERTIES LABELS install TIMEOUT 600)
endif()
# ---- end Debian package
