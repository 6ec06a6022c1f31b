# ganglion-run — runs a circuit file: ganglion-run CIRCUIT --ticks N --out DIR [...]
add_executable(ganglion_run main.cc run_dashboard.cc)
# GCC 12's false positive inside Boost.Asio's epoll reactor, as for apps/dashboard.
set_source_files_properties(run_dashboard.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
target_link_libraries(ganglion_run PRIVATE ganglion::cli ganglion::circuit ganglion::kernels ganglion::runtime ganglion::mpi
  ganglion::dashboard nlohmann_json::nlohmann_json ganglion_warnings)
target_compile_definitions(ganglion_run PRIVATE GANGLION_VERSION="${PROJECT_VERSION}")
# MODEL.nir runs through ganglion::nir when the build has it (kernels/nir needs HDF5).
if(TARGET ganglion::nir)
  target_sources(ganglion_run PRIVATE nir_command.cc)
  target_link_libraries(ganglion_run PRIVATE ganglion::nir)
  target_compile_definitions(ganglion_run PRIVATE GANGLION_HAVE_NIR=1)
endif()
# Plug-ins resolve ganglion's symbols against the executable's, so there is one copy of the runtime.
set_target_properties(ganglion_run PROPERTIES
  OUTPUT_NAME ganglion-run
  ENABLE_EXPORTS ON
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
install(TARGETS ganglion_run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
ganglion_man_page(ganglion_run ganglion-run "run a ganglion circuit file or a NIR graph and write its recordings and energy report")
# ganglion-plot draws a run folder (Python, with Debian's python3-numpy and python3-matplotlib); in the
# build tree it sits beside ganglion-run.
install(PROGRAMS ganglion-plot DESTINATION ${CMAKE_INSTALL_BINDIR})
ganglion_script_man_page(${CMAKE_CURRENT_SOURCE_DIR}/ganglion-plot ganglion-plot "draw a ganglion-run folder's recordings as PNG files")
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/ganglion-plot ${CMAKE_BINARY_DIR}/apps/ganglion-plot SYMBOLIC)

if(GANGLION_BUILD_TESTS)
  # Every example circuit runs through the program and writes its run folder. A glob over data, not sources
  # (sources are listed): a new example circuit becomes a test at the next configure.
  file(GLOB example_circuits CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/circuits/*.yaml)
  foreach(circuit ${example_circuits})
    get_filename_component(stem ${circuit} NAME_WE)
    add_test(NAME ganglion_run.example.${stem}
             COMMAND ganglion_run ${circuit} --ticks 200 --seed 3 --threads 2 --out ${CMAKE_CURRENT_BINARY_DIR}/runs/${stem} --force)
    set_tests_properties(ganglion_run.example.${stem} PROPERTIES LABELS apps PASS_REGULAR_EXPRESSION "total")
  endforeach()
  # ganglion-plot on real run folders: every figure is written and not blank; missing recorders are named.
  find_program(GANGLION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  ganglion_host_command(ganglion_run run_command)  # the script starts it: through the emulator in a cross build
  add_test(NAME ganglion_plot.draws_run_folders
           COMMAND ${GANGLION_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/plot/ganglion_plot_test.py ${run_command}
                   ${CMAKE_CURRENT_SOURCE_DIR}/ganglion-plot ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
  set_tests_properties(ganglion_plot.draws_run_folders PROPERTIES LABELS "apps;plots" ENVIRONMENT MPLBACKEND=Agg)
  # Usage errors: exit 2, the one refusal form (apps/common/cli.h) on stderr; --help: exit 0 on stdout.
  ganglion_exit_test(ganglion_run.rejects_unknown_flag ganglion_run 2 stderr
    [[^ganglion-run: unexpected arguments '--tick' '3' \(see ganglion-run --help\)]] x.yaml --ticks 3 --out x --tick 3)
  ganglion_exit_test(ganglion_run.rejects_ticks_that_do_not_fit_64_bits ganglion_run 2 stderr
    [[^ganglion-run: --ticks: expected an integer in \[1, 1099511627776\], got '99999999999999999999' \(see ganglion-run --help\)]]
    x.yaml --ticks 99999999999999999999 --out x)
  ganglion_exit_test(ganglion_run.rejects_threads_past_the_bound ganglion_run 2 stderr
    [[^ganglion-run: --threads: expected auto or an integer in \[1, 256\], got '100000' \(see ganglion-run --help\)]]
    x.yaml --ticks 3 --out x --threads 100000)
  ganglion_exit_test(ganglion_run.rejects_a_period_without_a_unit ganglion_run 2 stderr
    [[^ganglion-run: --realtime: expected a positive period with a unit \(ns, us, ms, s\) of at most 1 hour, e\.g\. 10ms, got '10' \(see ganglion-run --help\)]]
    x.yaml --ticks 3 --out x --realtime 10)
  ganglion_exit_test(ganglion_run.requires_the_run_folder ganglion_run 2 stderr
    [[^ganglion-run: --out is required \(or --resume DIR\) \(see ganglion-run --help\)]] x.yaml --ticks 3)
  ganglion_exit_test(ganglion_run.help_is_exit_0_on_stdout ganglion_run 0 stdout
    "^Runs a ganglion circuit file .*\nUsage: ganglion-run \\[OPTIONS\\] CIRCUIT\n.*--ticks N .*\\(required, unless --resume\\).*--checkpoint-every TICKS .*--resume DIR .*--threads T\\|auto .*--set NAME=VALUE .*exit codes: 0 ok, 1 run failed, 2 usage error, 3 circuit/plug-in/profile/checkpoint rejected, 130/143 stopped by SIGINT/SIGTERM"
    --help)
  if(TARGET ganglion::nir)
    ganglion_exit_test(ganglion_run.nir_rejects_ticks_past_the_bound ganglion_run 2 stderr
      [[^ganglion-run: --ticks: expected an integer in \[1, 4294967296\], got '99999999999999999999' \(see ganglion-run --help\)]]
      m.nir --dt 1e-4 --ticks 99999999999999999999 --out x)
    ganglion_exit_test(ganglion_run.nir_rejects_threads_past_the_bound ganglion_run 2 stderr
      [[^ganglion-run: --threads: expected auto or an integer in \[1, 256\], got '100000' \(see ganglion-run --help\)]]
      m.nir --dt 1e-4 --ticks 3 --out x --threads 100000)
    ganglion_exit_test(ganglion_run.nir_refuses_the_updated_order_with_exact_integration ganglion_run 2 stderr
      [[^ganglion-run: --current updated is an Euler order; --integration exact moves the current and v together \(see ganglion-run --help\)]]
      m.nir --dt 1e-4 --ticks 3 --out x --current updated --integration exact)
    ganglion_exit_test(ganglion_run.nir_help_is_exit_0_on_stdout ganglion_run 0 stdout
      "^Runs a NIR graph file .*\nUsage: ganglion-run \\[OPTIONS\\] MODEL\\.nir\n.*--dt SECONDS REQUIRED .*--input \\[NAME=\\]FILE .*exit codes: 0 ok, 1 run failed, 2 usage error, 3 model/input/profile rejected"
      m.nir --help)
  endif()
  add_test(NAME ganglion_run.plugin_model
           COMMAND ganglion_run ${PROJECT_SOURCE_DIR}/tests/data/circuits/izhikevich_rs.yaml --ticks 100
                   --out ${CMAKE_CURRENT_BINARY_DIR}/runs/izhikevich --force
                   --plugin $<TARGET_FILE_DIR:ganglion_run>/../examples/izhikevich_plugin/libizhikevich_plugin.so)
  set_tests_properties(ganglion_run.plugin_model PROPERTIES LABELS apps PASS_REGULAR_EXPRESSION "total")
  # --out into a folder that holds something: refused with exit 2 and the folder untouched; --force empties it.
  set(busy ${CMAKE_CURRENT_BINARY_DIR}/runs/busy)
  list(GET example_circuits 0 busy_circuit)
  add_test(NAME ganglion_run.refuses_a_non_empty_out_folder_with_exit_2
           COMMAND sh -c "rm -rf '${busy}' && mkdir -p '${busy}' && touch '${busy}/old' && \
'${run_command}' '${busy_circuit}' --ticks 5 --quiet --out '${busy}'; echo \"exit=$? old=$(ls '${busy}')\"")
  set_tests_properties(ganglion_run.refuses_a_non_empty_out_folder_with_exit_2 PROPERTIES LABELS apps
    PASS_REGULAR_EXPRESSION "busy: the folder exists and is not empty; give --force to start afresh \\(removes what is in it\\)\nexit=2 old=old\n")
  add_test(NAME ganglion_run.force_empties_the_out_folder_first
           COMMAND sh -c "rm -rf '${busy}-force' && mkdir -p '${busy}-force' && touch '${busy}-force/old' && \
'${run_command}' '${busy_circuit}' --ticks 5 --quiet --force --out '${busy}-force' && \
test ! -e '${busy}-force/old' && test -f '${busy}-force/config.json' && echo fresh")
  set_tests_properties(ganglion_run.force_empties_the_out_folder_first PROPERTIES LABELS apps PASS_REGULAR_EXPRESSION "^fresh\n$")
endif()
