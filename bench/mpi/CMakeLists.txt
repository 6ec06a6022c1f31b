# ganglion-cuba-ranks — Simulator::run on CUBA × SCALE in one process or across MPI ranks (run_cuba_x16.sh).
add_executable(ganglion_cuba_ranks cuba_ranks.cc)
target_link_libraries(ganglion_cuba_ranks PRIVATE ganglion::kernels ganglion::mpi ganglion::runtime ganglion_warnings)
set_target_properties(ganglion_cuba_ranks PROPERTIES
  OUTPUT_NAME ganglion-cuba-ranks
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
