# MPI across processes (docs/scaling.md): ganglion-cuba and a circuit through ganglion-run under mpirun give
# what one process gives, byte for byte, and a failing rank ends the job. Label mpi; all under 60 s together.
find_program(GANGLION_MPIRUN NAMES mpirun mpiexec)
if(NOT GANGLION_MPIRUN)
  return()
endif()
set(mpi_circuit ${PROJECT_SOURCE_DIR}/tests/data/circuits/mpi_cuba_cores.yaml)
foreach(shape "2;1" "2;2" "3;1")
  list(GET shape 0 ranks)
  list(GET shape 1 threads)
  set(name ${ranks}_ranks_x_${threads}_threads)
  add_test(NAME mpi.cuba_matches_one_process_at_${name}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/matches_one_process.sh ${GANGLION_MPIRUN} ${ranks} ${threads}
                   ${CMAKE_CURRENT_BINARY_DIR}/cuba_${name} cuba $<TARGET_FILE:ganglion_cuba>)
  add_test(NAME mpi.circuit_matches_one_process_at_${name}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/matches_one_process.sh ${GANGLION_MPIRUN} ${ranks} ${threads}
                   ${CMAKE_CURRENT_BINARY_DIR}/circuit_${name} run $<TARGET_FILE:ganglion_run> ${mpi_circuit})
  set_tests_properties(mpi.cuba_matches_one_process_at_${name} mpi.circuit_matches_one_process_at_${name}
    PROPERTIES LABELS mpi TIMEOUT 30)
endforeach()
add_test(NAME mpi.rank_failure_ends_the_job_naming_the_rank
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rank_failure_ends_the_job.sh ${GANGLION_MPIRUN}
                 $<TARGET_FILE:ganglion_run> ${mpi_circuit} ${CMAKE_CURRENT_BINARY_DIR}/rank_failure)
set_tests_properties(mpi.rank_failure_ends_the_job_naming_the_rank PROPERTIES LABELS mpi TIMEOUT 40)
