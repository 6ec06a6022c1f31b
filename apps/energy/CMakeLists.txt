# apps/energy — the spikes-per-joule benchmark: a library (ganglion_energy_bench, so tests link it) and
# the ganglion-energy program. The hexapod and circuit workloads are compiled in when their targets exist
# in this build; without them the workload reports "not available in this build".
add_library(ganglion_energy_bench
  energy_bench_report.cc
  energy_options.cc
  host_meter.cc
  workloads.cc)
add_library(ganglion::energy_bench ALIAS ganglion_energy_bench)
# energy_options.cc prints the version for --version.
set_source_files_properties(energy_options.cc PROPERTIES COMPILE_DEFINITIONS GANGLION_VERSION="${PROJECT_VERSION}")
target_link_libraries(ganglion_energy_bench PUBLIC ganglion::cli ganglion::kernels ganglion::runtime PRIVATE ganglion_warnings)
if(TARGET ganglion_hexapod_app)
  target_link_libraries(ganglion_energy_bench PUBLIC ganglion_hexapod_app)
  target_compile_definitions(ganglion_energy_bench PUBLIC GANGLION_ENERGY_HAVE_HEXAPOD=1)
else()
  ganglion_left_out("ganglion-energy hexapod workload (no apps/hexapod)")
endif()
if(TARGET ganglion::circuit)
  target_link_libraries(ganglion_energy_bench PUBLIC ganglion::circuit)
  target_compile_definitions(ganglion_energy_bench PUBLIC GANGLION_ENERGY_HAVE_CIRCUIT=1)
  if(TARGET ganglion::nir)  # circuit groups `graph: FILE.nir`
    target_link_libraries(ganglion_energy_bench PRIVATE ganglion::nir)
    target_compile_definitions(ganglion_energy_bench PRIVATE GANGLION_HAVE_NIR=1)
  endif()
else()
  ganglion_left_out("ganglion-energy circuit workload (no kernels/circuit)")
endif()

add_executable(ganglion_energy main.cc)
target_link_libraries(ganglion_energy PRIVATE ganglion_energy_bench ganglion_warnings)
target_compile_definitions(ganglion_energy PRIVATE GANGLION_VERSION="${PROJECT_VERSION}")
set_target_properties(ganglion_energy PROPERTIES
  OUTPUT_NAME ganglion-energy
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
install(TARGETS ganglion_energy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
ganglion_man_page(ganglion_energy ganglion-energy "price spiking workloads with neuromorphic energy profiles")
ganglion_shipped_data(plot_energy.py ${CMAKE_CURRENT_SOURCE_DIR}/plot_energy.py PROGRAM)

if(GANGLION_BUILD_TESTS)
  add_test(NAME ganglion_energy.random_small COMMAND ganglion_energy --workload random --size 200 --ticks 10 --profile paper)
  set_tests_properties(ganglion_energy.random_small PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "activation sparsity +0\\.9[0-9]+\n.*per synaptic operation")
  # Usage errors: exit 2, the one refusal form (apps/common/cli.h) on stderr; --help: exit 0 on stdout.
  ganglion_exit_test(ganglion_energy.rejects_unknown_flag ganglion_energy 2 stderr
    [[^ganglion-energy: unexpected arguments '--sise' '3' \(see ganglion-energy --help\)]] --workload random --sise 3)
  ganglion_exit_test(ganglion_energy.rejects_a_size_that_is_not_a_number ganglion_energy 2 stderr
    [[^ganglion-energy: --size: expected an integer in \[1, 4194304\], got 'ten' \(see ganglion-energy --help\)]]
    --workload random --size ten)
  ganglion_exit_test(ganglion_energy.rejects_ticks_that_do_not_fit_64_bits ganglion_energy 2 stderr
    [[^ganglion-energy: --ticks: expected an integer in \[1, 1099511627776\], got '99999999999999999999' \(see ganglion-energy --help\)]]
    --workload random --ticks 99999999999999999999)
  ganglion_exit_test(ganglion_energy.rejects_an_unknown_profile ganglion_energy 2 stderr
    [[^ganglion-energy: --profile: .*nosuchchip.* \(see ganglion-energy --help\)]] --workload random --profile nosuchchip)
  ganglion_exit_test(ganglion_energy.help_is_exit_0_on_stdout ganglion_energy 0 stdout
    "^Counts every operation .*\nUsage: ganglion-energy \\[OPTIONS\\]\n.*--workload W REQUIRED .*--seeds K .*Exit status: 0 success;"
    --help)
  # plot_energy.py on real reports: every normalisation drawn, equal work per bar, `paper` only when asked.
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  ganglion_host_command(ganglion_energy energy_command)
  add_test(NAME plot_energy.draws_equal_work_figures
           COMMAND ${GANGLION_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/plot/plot_energy_test.py ${energy_command}
                   ${CMAKE_CURRENT_SOURCE_DIR}/plot_energy.py ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
  set_tests_properties(plot_energy.draws_equal_work_figures PROPERTIES LABELS "apps;plots" ENVIRONMENT MPLBACKEND=Agg)
endif()
