# The Python module in a cross build (docs/python.md, "On a Pi"). Included before find_package(Python3).
#
# pybind11's CMake asks an interpreter two things at configure time, whether Python is a debug build and the
# module's file suffix, and FindPython wants an interpreter beside the headers. The target's python3 cannot run
# here without the emulator, so:
#   headers      the sysroot's (python3-dev for the target, put there by tools/make-sysroot.sh);
#   interpreter  the host's python3, which must be the same version as the sysroot's (checked); Debian's
#                python3 is a release build on every architecture, which is the one answer asked of it;
#   suffix       the target's EXT_SUFFIX (".cpython-311-aarch64-linux-gnu.so"), read from the sysroot's
#                _sysconfigdata, so the target's interpreter imports the module.
# Sets Python3_EXECUTABLE, Python3_INCLUDE_DIR and PYTHON_MODULE_EXTENSION; without python3-dev in the sysroot it
# sets nothing and find_package(Python3) finds no headers, so the module is left out.

# A lookup of the sysroot's header, not a source list.
file(GLOB ganglion_target_python_headers "${CMAKE_SYSROOT}/usr/include/python3.*/Python.h")
list(LENGTH ganglion_target_python_headers ganglion_count)
if(NOT ganglion_count EQUAL 1)
  message(STATUS "Python module: no single python3.X/Python.h in the sysroot ${CMAKE_SYSROOT}")
  return()
endif()
get_filename_component(ganglion_include "${ganglion_target_python_headers}" DIRECTORY)
get_filename_component(ganglion_version "${ganglion_include}" NAME)  # python3.11
string(REPLACE "python" "" ganglion_version "${ganglion_version}")

find_program(ganglion_host_python NAMES python${ganglion_version} PATHS /usr/bin NO_DEFAULT_PATH
             NO_CMAKE_FIND_ROOT_PATH)
if(NOT ganglion_host_python)
  message(STATUS "Python module: the host has no python${ganglion_version}, the sysroot's version")
  return()
endif()

set(ganglion_sysconfig
    "${CMAKE_SYSROOT}/usr/lib/python${ganglion_version}/_sysconfigdata__${GANGLION_TARGET_TRIPLE}.py")
if(NOT EXISTS "${ganglion_sysconfig}")
  message(STATUS "Python module: no ${ganglion_sysconfig}")
  return()
endif()
file(STRINGS "${ganglion_sysconfig}" ganglion_suffix REGEX "'EXT_SUFFIX': '[^']+'" LIMIT_COUNT 1)
string(REGEX REPLACE ".*'EXT_SUFFIX': '([^']+)'.*" "\\1" ganglion_suffix "${ganglion_suffix}")
if(NOT ganglion_suffix MATCHES "^\\.cpython-.*\\.so$")
  message(STATUS "Python module: no EXT_SUFFIX in ${ganglion_sysconfig}")
  return()
endif()

set(Python3_EXECUTABLE "${ganglion_host_python}")
set(Python3_INCLUDE_DIR "${ganglion_include}")
# pybind11 asks the interpreter only for what is not already set, and drops its cached answers when the
# interpreter changes; plain variables hold, and the last-interpreter entry keeps it from asking.
set(PYTHON_MODULE_EXTENSION "${ganglion_suffix}")
set(PYTHON_IS_DEBUG 0)
set(PYBIND11_PYTHON_EXECUTABLE_LAST "${ganglion_host_python}" CACHE INTERNAL "")
message(STATUS "Python module for the target: headers ${ganglion_include}, suffix ${ganglion_suffix}")
