# ganglion-bench — the Google Benchmark suites (docs/benchmarks.md). Every bench/*.cc is a suite;
# hexapod_bench.cc joins only when the hexapod app's library is part of this build.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(NOT TARGET ganglion_hexapod_app)
  list(FILTER bench_sources EXCLUDE REGEX "/hexapod_bench\\.cc$")
endif()
if(NOT TARGET ganglion::devices)
  list(FILTER bench_sources EXCLUDE REGEX "/devices_bench\\.cc$")
endif()
add_executable(ganglion_bench ${bench_sources})
target_link_libraries(ganglion_bench PRIVATE ganglion::kernels ganglion::runtime benchmark::benchmark_main
                      ganglion_warnings)
if(TARGET ganglion_hexapod_app)
  target_link_libraries(ganglion_bench PRIVATE ganglion_hexapod_app)
endif()
if(TARGET ganglion::devices)
  target_link_libraries(ganglion_bench PRIVATE ganglion::devices)
endif()
# mujoco_bench.cc is empty unless this link brings its GANGLION_HAVE_OSMESA definition.
if(TARGET ganglion::devices_mujoco)
  target_link_libraries(ganglion_bench PRIVATE ganglion::devices_mujoco)
endif()
set_target_properties(ganglion_bench PROPERTIES
  OUTPUT_NAME ganglion-bench
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# The MPI benchmark program (docs/benchmarks.md, "MPI ranks"); without MPI it times one process only.
add_subdirectory(mpi)
