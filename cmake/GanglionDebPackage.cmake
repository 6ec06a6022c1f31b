# The Debian package: `cpack -G DEB` in a build folder → ganglion_<version>_<arch>.deb.
# One package with the programs, their shipped data in /usr/share/ganglion (cmake/GanglionData.cmake), the
# robot's default configs in /etc/ganglion (conffiles), the docs, copyright and changelog, and the
# ganglion-hexapod systemd unit, installed disabled. It holds the install components "Unspecified" (the apps'
# install rules) and "system" (/etc/ganglion and the unit, apps/hexapod/CMakeLists.txt), not the
# "development" headers and static libraries (cmake/GanglionInstall.cmake). Binaries are stripped. The postinst
# (cmake/debian/postinst) creates the service user `ganglion`; nothing enables or starts the unit.
# Architecture from the compiler's target, so the aarch64 preset makes an arm64 package.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(ganglion_deb_architecture arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(ganglion_deb_architecture amd64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(ganglion_deb_architecture armhf)
else()
  set(ganglion_deb_architecture ${CMAKE_SYSTEM_PROCESSOR})
endif()
# The Python tools (plots.py, plot_energy.py, ganglion-plot) need matplotlib, and ganglion-plot and the
# Python module (python/) numpy; the postinst needs adduser.
set(ganglion_deb_depends python3-matplotlib python3-numpy adduser)
if(TARGET ganglion_python)
  # The module is built for one CPython minor version (its file suffix names it), the one it must run on.
  math(EXPR ganglion_next_minor "${Python3_VERSION_MINOR} + 1")
  list(PREPEND ganglion_deb_depends "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})"
       "python3 (<< ${Python3_VERSION_MAJOR}.${ganglion_next_minor})")
else()
  list(PREPEND ganglion_deb_depends python3)
endif()
if(CMAKE_CROSSCOMPILING)
  # dpkg-shlibdeps cannot see a cross build's libraries: name them by their Debian 12 / Pi OS bookworm names.
  list(APPEND ganglion_deb_depends "libc6 (>= 2.36)" "libstdc++6 (>= 12)" "libgcc-s1")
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
  if(TARGET ganglion::nir)
    list(APPEND ganglion_deb_depends libhdf5-103-1)
  endif()
  if(TARGET ganglion::devices_mujoco)
    list(APPEND ganglion_deb_depends libmujoco2.2.2)
    get_target_property(ganglion_mujoco_definitions ganglion_devices_mujoco INTERFACE_COMPILE_DEFINITIONS)
    if("GANGLION_HAVE_OSMESA=1" IN_LIST ganglion_mujoco_definitions)
      list(APPEND ganglion_deb_depends libosmesa6)
    endif()
  endif()
else()
  # Native: the shared-library dependencies come from dpkg-shlibdeps, with the versions the binaries need.
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()
list(JOIN ganglion_deb_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ganglion)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "ganglion maintainers <ganglion@example.org>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ganglion maintainers <ganglion@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "neuromorphic runtime; a spiking CPG that learns to walk on a RaspClaws hexapod")
# (lintian: extended description lines of at most 80 characters; CPack indents each line itself.)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Event-driven spiking-neuron runtime with energy accounting (ganglion-energy,\nganglion-run) and the hexapod app (ganglion-hexapod) that drives an Adeept\nRaspClaws from a Raspberry Pi. The ganglion-hexapod.service unit is\ninstalled disabled.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${ganglion_deb_architecture})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_CMAKE_PROJECTS "${CMAKE_BINARY_DIR};ganglion;Unspecified;/;${CMAKE_BINARY_DIR};ganglion;system;/")
set(CPACK_STRIP_FILES ON)
# copyright and changelog (a native package: changelog.gz, compressed without a timestamp).
configure_file(${PROJECT_SOURCE_DIR}/cmake/debian/changelog.in ${PROJECT_BINARY_DIR}/debian/changelog @ONLY)
execute_process(COMMAND gzip -9nf ${PROJECT_BINARY_DIR}/debian/changelog COMMAND_ERROR_IS_FATAL ANY)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/debian/copyright ${PROJECT_BINARY_DIR}/debian/changelog.gz
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT system EXCLUDE_FROM_ALL)
set(ganglion_deb_conffiles ${PROJECT_BINARY_DIR}/debian/conffiles)
file(WRITE ${ganglion_deb_conffiles} "/etc/ganglion/robot.yaml\n/etc/ganglion/raspclaws_calibration.yaml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${ganglion_deb_conffiles} ${PROJECT_SOURCE_DIR}/cmake/debian/postinst)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
# The test runs the unpacked programs; a cross build's through its emulator (qemu-user), without MuJoCo.
string(JOIN " " ganglion_deb_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
# A cross build's Python module runs in the sysroot's python3 (cmake/GanglionCrossPython.cmake).
set(ganglion_deb_python /usr/bin/python3)
if(CMAKE_CROSSCOMPILING)
  set(ganglion_deb_python ${CMAKE_SYSROOT}/usr/bin/python3)
endif()
set(ganglion_deb_run_mujoco 0)
if(TARGET ganglion::devices_mujoco AND NOT CMAKE_CROSSCOMPILING)
  set(ganglion_deb_run_mujoco 1)
endif()
# Only a build that makes the package users get is tested: a sanitizer build's programs need the sanitizer
# runtimes (libasan, libtsan) and their environment, so its package is not one anybody installs.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(ganglion_deb_testable OFF)
else()
  set(ganglion_deb_testable ON)
endif()
if(GANGLION_BUILD_TESTS AND ganglion_deb_testable AND TARGET ganglion-hexapod AND TARGET ganglion::devices_robot)
  add_test(NAME ganglion.deb_package
           COMMAND ${PROJECT_SOURCE_DIR}/tests/install/deb_package_test.sh ${CMAKE_BINARY_DIR}
                   ${ganglion_deb_architecture} ${PROJECT_SOURCE_DIR} ${ganglion_deb_run_mujoco}
                   "${ganglion_deb_emulator}" "${ganglion_deb_python}")
  set_tests_properties(ganglion.deb_package PROPERTIES LABELS install TIMEOUT 600)
endif()
