# ganglion-cuba — runs the CUBA benchmark network and prints its counts, timing and energy report.
add_executable(ganglion_cuba main.cc)
target_link_libraries(ganglion_cuba PRIVATE ganglion::cli ganglion::kernels ganglion::runtime ganglion::mpi ganglion_warnings)
target_compile_definitions(ganglion_cuba PRIVATE GANGLION_VERSION="${PROJECT_VERSION}")
set_target_properties(ganglion_cuba PROPERTIES
  OUTPUT_NAME ganglion-cuba
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
install(TARGETS ganglion_cuba RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
ganglion_man_page(ganglion_cuba ganglion-cuba "run the CUBA benchmark network and report its spikes, speed and energy")

if(GANGLION_BUILD_TESTS)
  add_test(NAME ganglion_cuba.runs_50_ms COMMAND ganglion_cuba --seconds 0.05 --energy loihi)
  set_tests_properties(ganglion_cuba.runs_50_ms PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "spikes: [0-9]+\nmean_rate_hz: [0-9.]+\nsynaptic_operations: [0-9]+\nsimulation_seconds: ")
  # Scale 1 keeps the Loihi layout and its spikes; scale 2 is 8000 neurons on 2 cores of min(2000·K, 16000) = 4000,
  # the same spikes at 1 and 2 threads (seed 1, 50 ms).
  add_test(NAME ganglion_cuba.scale_1_is_the_loihi_layout_of_4000_neurons
           COMMAND ganglion_cuba --seconds 0.05 --threads 1 --scale 1)
  set_tests_properties(ganglion_cuba.scale_1_is_the_loihi_layout_of_4000_neurons PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "^spikes: 1273\n.*\nneurons: 4000\nsynapses: 320115\n.*\ncores: 5\n")
  foreach(threads 1 2)
    add_test(NAME ganglion_cuba.scale_2_runs_8000_neurons_at_${threads}_threads
             COMMAND ganglion_cuba --seconds 0.05 --threads ${threads} --scale 2)
    set_tests_properties(ganglion_cuba.scale_2_runs_8000_neurons_at_${threads}_threads PROPERTIES
      LABELS apps
      PASS_REGULAR_EXPRESSION "^spikes: 2782\n.*\nneurons: 8000\nsynapses: 640764\n.*\ncores: 2\nthreads: ${threads}\n")
  endforeach()
  add_test(NAME ganglion_cuba.core_size_sets_the_cores_at_scale_2
           COMMAND ganglion_cuba --seconds 0.05 --threads 1 --scale 2 --core-size 800)
  set_tests_properties(ganglion_cuba.core_size_sets_the_cores_at_scale_2 PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "^spikes: 2782\n.*\nneurons: 8000\n.*\ncores: 10\n")
  # Usage errors: exit 2, the one refusal form (apps/common/cli.h) on stderr; --help: exit 0 on stdout.
  ganglion_exit_test(ganglion_cuba.rejects_unknown_flag ganglion_cuba 2 stderr
    [[^ganglion-cuba: unexpected arguments '--second' '1' \(see ganglion-cuba --help\)]] --second 1)
  ganglion_exit_test(ganglion_cuba.rejects_seconds_outside_the_range ganglion_cuba 2 stderr
    [[^ganglion-cuba: --seconds: expected a number in \(0, 100000000\], got '-1' \(see ganglion-cuba --help\)]]
    --seconds -1)
  ganglion_exit_test(ganglion_cuba.rejects_threads_that_are_not_a_count ganglion_cuba 2 stderr
    [[^ganglion-cuba: --threads: expected auto or an integer in \[1, 256\], got 'zero' \(see ganglion-cuba --help\)]]
    --threads zero)
  ganglion_exit_test(ganglion_cuba.rejects_threads_past_the_bound ganglion_cuba 2 stderr
    [[^ganglion-cuba: --threads: expected auto or an integer in \[1, 256\], got '100000' \(see ganglion-cuba --help\)]]
    --threads 100000)
  foreach(scale 0 65 x)
    ganglion_exit_test(ganglion_cuba.rejects_scale_${scale} ganglion_cuba 2 stderr
      "^ganglion-cuba: --scale: expected an integer in \\[1, 64\\], got '${scale}' \\(see ganglion-cuba --help\\)"
      --scale ${scale})
  endforeach()
  ganglion_exit_test(ganglion_cuba.rejects_a_seed_that_does_not_fit_64_bits ganglion_cuba 2 stderr
    [[^ganglion-cuba: --seed: expected an integer in \[0, 18446744073709551615\], got '99999999999999999999' \(see ganglion-cuba --help\)]]
    --seed 99999999999999999999)
  ganglion_exit_test(ganglion_cuba.rejects_an_unknown_energy_profile ganglion_cuba 2 stderr
    [[^ganglion-cuba: --energy: .*nosuchchip.* \(see ganglion-cuba --help\)]] --energy nosuchchip)
  ganglion_exit_test(ganglion_cuba.help_is_exit_0_on_stdout ganglion_cuba 0 stdout
    "^Runs the CUBA benchmark network .*\nUsage: ganglion-cuba \\[OPTIONS\\]\n.*--seconds S .*--threads T\\|auto .*Exit status: 0 success, 1 run or file error, 2 bad flags or values\\."
    --help)
endif()
