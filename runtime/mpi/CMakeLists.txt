# ganglion::mpi — a program's place in an MPI job (mpi_session.h) and the Simulator's rank exchange over
# MPI (runtime/rank_exchange.h). Without GANGLION_WITH_MPI the same Session makes every program a process
# of its own, so programs link it either way and no MPI header reaches the runtime's.
if(GANGLION_WITH_MPI)
  add_library(ganglion_mpi mpi_session.cc)
  target_link_libraries(ganglion_mpi PUBLIC ganglion::runtime PRIVATE MPI::MPI_C $<BUILD_INTERFACE:ganglion_warnings>)
  # The C interface from C++: without these, mpi.h pulls in the deprecated C++ bindings, which MPI_C does not link.
  target_compile_definitions(ganglion_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
else()
  add_library(ganglion_mpi single_session.cc)
  target_link_libraries(ganglion_mpi PUBLIC ganglion::runtime PRIVATE $<BUILD_INTERFACE:ganglion_warnings>)
endif()
add_library(ganglion::mpi ALIAS ganglion_mpi)
