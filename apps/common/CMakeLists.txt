# apps/common — what the programs share: the command-line layer on CLI11 (Debian's libcli11-dev, header-only).
find_package(CLI11 2.1 CONFIG REQUIRED)
add_library(ganglion_cli STATIC cli.cc)
add_library(ganglion::cli ALIAS ganglion_cli)
target_include_directories(ganglion_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(ganglion_cli PUBLIC CLI11::CLI11 ganglion::runtime PRIVATE $<BUILD_INTERFACE:ganglion_warnings>)
set_target_properties(ganglion_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
