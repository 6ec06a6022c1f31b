# Cross-compiles for a 64-bit Raspberry Pi (Debian 12 / Pi OS bookworm, aarch64) from an x86_64 Debian host.
#
# Needs: crossbuild-essential-arm64 (the compilers), qemu-user-static (to run tests), and an arm64
# sysroot built by tools/make-sysroot.sh. The arm64 -dev packages are not installed next to the host's:
# multiarch co-installation of OpenCV removes the amd64 OpenCV.
#
# Sysroot, first found: -DGANGLION_SYSROOT=..., env GANGLION_SYSROOT, <repo>/build/sysroot-arm64.
# The default is taken relative to this file, not CMAKE_SOURCE_DIR: CMake reads toolchain files again
# inside try_compile projects, where CMAKE_SOURCE_DIR is a scratch folder.

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(GANGLION_TARGET_TRIPLE aarch64-linux-gnu)

if(NOT GANGLION_SYSROOT)
  if(DEFINED ENV{GANGLION_SYSROOT} AND NOT "$ENV{GANGLION_SYSROOT}" STREQUAL "")
    set(GANGLION_SYSROOT "$ENV{GANGLION_SYSROOT}")
  else()
    get_filename_component(GANGLION_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../build/sysroot-arm64" ABSOLUTE)
  endif()
endif()
set(GANGLION_SYSROOT "${GANGLION_SYSROOT}" CACHE PATH "arm64 sysroot made by tools/make-sysroot.sh")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES GANGLION_SYSROOT)
if(NOT EXISTS "${GANGLION_SYSROOT}/usr/lib/${GANGLION_TARGET_TRIPLE}")
  message(FATAL_ERROR "No arm64 sysroot at ${GANGLION_SYSROOT}: run tools/make-sysroot.sh "
                      "(or set GANGLION_SYSROOT to where it is).")
endif()

set(CMAKE_C_COMPILER ${GANGLION_TARGET_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${GANGLION_TARGET_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${GANGLION_TARGET_TRIPLE})

# --sysroot on every compile and link.
set(CMAKE_SYSROOT "${GANGLION_SYSROOT}")

# The linker must find the dependencies of shared libraries (OpenCV pulls in dozens) inside the sysroot.
# libblas/liblapack live in subfolders where update-alternatives would have linked them from.
set(ganglion_rpath_link "")
foreach(dir usr/lib/${GANGLION_TARGET_TRIPLE} lib/${GANGLION_TARGET_TRIPLE}
            usr/lib/${GANGLION_TARGET_TRIPLE}/blas usr/lib/${GANGLION_TARGET_TRIPLE}/lapack)
  string(APPEND ganglion_rpath_link " -Wl,-rpath-link,${GANGLION_SYSROOT}/${dir}")
endforeach()
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ganglion_rpath_link}")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${ganglion_rpath_link}")
set(CMAKE_MODULE_LINKER_FLAGS_INIT "${ganglion_rpath_link}")

# Libraries, headers and CMake packages come from the sysroot only; programs from the host.
set(CMAKE_FIND_ROOT_PATH "${GANGLION_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (e.g. libgpiod) reads the sysroot's .pc files and prefixes the paths it prints.
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${GANGLION_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR}
    "${GANGLION_SYSROOT}/usr/lib/${GANGLION_TARGET_TRIPLE}/pkgconfig:${GANGLION_SYSROOT}/usr/lib/pkgconfig:${GANGLION_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

# ctest, add_test and gtest_discover_tests run target binaries through qemu-user; -L makes it load the
# dynamic linker and libraries from the sysroot.
find_program(GANGLION_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(GANGLION_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${GANGLION_QEMU_AARCH64};-L;${GANGLION_SYSROOT}")
else()
  message(WARNING "qemu-aarch64-static not found (apt-get install qemu-user-static): "
                  "aarch64 tests cannot run on this host.")
endif()
