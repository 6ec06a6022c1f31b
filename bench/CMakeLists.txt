# ganglion-bench — the Google Benchmark suites (docs/benchmarks.md), one per file listed here;
# hexapod_bench.cc joins only when the hexapod app's library is part of this build, devices_bench.cc only
# with the devices.
find_package(benchmark REQUIRED)
add_executable(ganglion_bench
  host_cost_bench.cc
  mujoco_bench.cc
  runtime_bench.cc
)
target_link_libraries(ganglion_bench PRIVATE ganglion::kernels ganglion::runtime benchmark::benchmark_main
                      ganglion_warnings)
if(TARGET ganglion_hexapod_app)
  target_sources(ganglion_bench PRIVATE hexapod_bench.cc)
  target_link_libraries(ganglion_bench PRIVATE ganglion_hexapod_app)
endif()
if(TARGET ganglion::devices)
  target_sources(ganglion_bench PRIVATE devices_bench.cc)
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
