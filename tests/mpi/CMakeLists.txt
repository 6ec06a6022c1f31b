# MPI across processes (docs/scaling.md): ganglion-cuba, and a circuit or a NIR graph through ganglion-run, under
# mpirun give what one process gives, byte for byte, also after a stop and a resume, and a failing rank ends the
# job; a ganglion-hexapod sweep spread over ranks writes the one-process sweep folder. Label mpi; the cuba and
# circuit ones under 60 s together, the NIR ones under 20 s, the hexapod ones under 30 s.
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
# Learning: each rank learns its own cores; rank 0 writes the weight recorders and final_weights.csv with the
# weights of every core, and energy.json's effective operations count every core's rows.
set(mpi_plastic_circuit ${PROJECT_SOURCE_DIR}/tests/data/circuits/mpi_plastic_cores.yaml)
foreach(shape "2;1" "2;2")
  list(GET shape 0 ranks)
  list(GET shape 1 threads)
  set(name ${ranks}_ranks_x_${threads}_threads)
  add_test(NAME mpi.plastic_circuit_matches_one_process_at_${name}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/matches_one_process.sh ${GANGLION_MPIRUN} ${ranks} ${threads}
                   ${CMAKE_CURRENT_BINARY_DIR}/plastic_${name} run $<TARGET_FILE:ganglion_run> ${mpi_plastic_circuit})
  set_tests_properties(mpi.plastic_circuit_matches_one_process_at_${name} PROPERTIES LABELS mpi TIMEOUT 30
    PASS_REGULAR_EXPRESSION "identical: printed results and 11 file\\(s\\)")
endforeach()
add_test(NAME mpi.rank_failure_ends_the_job_naming_the_rank
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rank_failure_ends_the_job.sh ${GANGLION_MPIRUN}
                 $<TARGET_FILE:ganglion_run> ${mpi_circuit} ${CMAKE_CURRENT_BINARY_DIR}/rank_failure)
set_tests_properties(mpi.rank_failure_ends_the_job_naming_the_rank PROPERTIES LABELS mpi TIMEOUT 80)
# A SIGTERM stop on the ranks, all or rank 1: mpirun passes rank 0's 143 on.
foreach(target ranks rank1)
  add_test(NAME mpi.signal_stop_to_${target}_gives_its_documented_exit_status
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/signal_stop_exit_status.sh ${GANGLION_MPIRUN}
                   $<TARGET_FILE:ganglion_run> ${mpi_circuit} ${CMAKE_CURRENT_BINARY_DIR}/signal_stop_${target} ${target})
  set_tests_properties(mpi.signal_stop_to_${target}_gives_its_documented_exit_status PROPERTIES LABELS mpi TIMEOUT 80)
endforeach()
# State recorders: rank 0 writes the state of every rank's neurons, sampled by their owners.
add_test(NAME mpi.state_recorder_circuit_matches_one_process_at_2_ranks_x_1_threads
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/matches_one_process.sh ${GANGLION_MPIRUN} 2 1
                 ${CMAKE_CURRENT_BINARY_DIR}/state_2_ranks run $<TARGET_FILE:ganglion_run>
                 ${PROJECT_SOURCE_DIR}/examples/circuits/loihi_chain.yaml)
set_tests_properties(mpi.state_recorder_circuit_matches_one_process_at_2_ranks_x_1_threads PROPERTIES LABELS mpi
  TIMEOUT 30)

# NIR graphs: ganglion-run MODEL.nir under mpirun writes the one-process run folder byte for byte, with every rank
# simulating cores of its own, and its outputs are those of tests/nir/nir_h5.py's numpy simulation.
if(TARGET ganglion::nir AND TARGET ganglion_run)
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(GANGLION_PYTHON3 python3)
  foreach(shape "2;1" "3;2")
    list(GET shape 0 ranks)
    list(GET shape 1 threads)
    set(name ${ranks}_ranks_x_${threads}_threads)
    add_test(NAME mpi.nir_graph_matches_one_process_at_${name}
             COMMAND ${GANGLION_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/nir_matches_one_process.py ${GANGLION_MPIRUN} ${ranks}
                     ${threads} $<TARGET_FILE:ganglion_run> ${CMAKE_CURRENT_BINARY_DIR}/nir_${name})
    set_tests_properties(mpi.nir_graph_matches_one_process_at_${name} PROPERTIES LABELS mpi TIMEOUT 60
      PASS_REGULAR_EXPRESSION "identical: printed results and 5 file\\(s\\) at ${ranks} ranks")
  endforeach()
endif()

# Checkpoints: a circuit run under mpirun with --checkpoint-every, stopped by SIGTERM on rank 1, resumed at the
# same ranks and in one process, writes the files of an uninterrupted one-process run (learning, weight and
# spike recorders; a state recorder).
foreach(case "plastic;${mpi_plastic_circuit}" "state;${PROJECT_SOURCE_DIR}/examples/circuits/loihi_chain.yaml")
  list(GET case 0 kind)
  list(GET case 1 circuit)
  add_test(NAME mpi.${kind}_circuit_stopped_at_2_ranks_resumes_to_the_one_process_files
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/resume_matches_one_process.sh ${GANGLION_MPIRUN} 2
                   ${CMAKE_CURRENT_BINARY_DIR}/resume_${kind} $<TARGET_FILE:ganglion_run> ${circuit})
  set_tests_properties(mpi.${kind}_circuit_stopped_at_2_ranks_resumes_to_the_one_process_files PROPERTIES
    LABELS mpi TIMEOUT 40 PASS_REGULAR_EXPRESSION "identical: [0-9]+ file\\(s\\) after a SIGTERM at 2 ranks")
endforeach()

# ganglion-hexapod: a sweep shares its runs among the ranks and rank 0 writes the one-process folder; a signal
# on one rank ends the job with a partial summary; every other command is refused on every rank.
if(TARGET ganglion-hexapod)
  set(sweeps paper:2 paper:3)  # body:ranks
  if(TARGET ganglion::devices_mujoco)
    list(APPEND sweeps mujoco:2)
  endif()
  foreach(sweep ${sweeps})
    string(REPLACE ":" ";" sweep ${sweep})
    list(GET sweep 0 body)
    list(GET sweep 1 ranks)
    set(name mpi.hexapod_${body}_sweep_matches_one_process_at_${ranks}_ranks)
    add_test(NAME ${name}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hexapod_sweep_matches_one_process.sh ${GANGLION_MPIRUN} ${ranks}
                     ${CMAKE_CURRENT_BINARY_DIR}/hexapod_${body}_sweep_${ranks} $<TARGET_FILE:ganglion-hexapod> ${body})
    set_tests_properties(${name} PROPERTIES LABELS mpi TIMEOUT 30)
  endforeach()
  foreach(signalled 1 all)
    add_test(NAME mpi.hexapod_sweep_signal_on_rank_${signalled}_ends_with_a_partial_summary
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hexapod_sweep_signal.sh ${GANGLION_MPIRUN}
                     ${CMAKE_CURRENT_BINARY_DIR}/hexapod_signal_${signalled} $<TARGET_FILE:ganglion-hexapod> ${signalled})
    set_tests_properties(mpi.hexapod_sweep_signal_on_rank_${signalled}_ends_with_a_partial_summary
      PROPERTIES LABELS mpi TIMEOUT 80)
  endforeach()
  add_test(NAME mpi.hexapod_learn_is_refused_across_ranks
           COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/hexapod_learn' && ${GANGLION_MPIRUN} -np 2 --oversubscribe \
--allow-run-as-root '$<TARGET_FILE:ganglion-hexapod>' learn --ticks 10 --out '${CMAKE_CURRENT_BINARY_DIR}/hexapod_learn' 2>&1; \
echo \"exit=$? folder=$(test -e '${CMAKE_CURRENT_BINARY_DIR}/hexapod_learn' && echo made || echo none)\"")
  set_tests_properties(mpi.hexapod_learn_is_refused_across_ranks PROPERTIES LABELS mpi TIMEOUT 30
    PASS_REGULAR_EXPRESSION "rank [01]: ganglion-hexapod: learn runs in one process; only sweep spreads over MPI ranks \\(its runs are shared among them\\): start learn without mpirun or srun \\(see ganglion-hexapod learn --help\\)\n.*exit=2 folder=none\n")
endif()
