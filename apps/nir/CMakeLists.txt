# ganglion-nir — show NIR graph files, convert circuits to NIR (needs ganglion::nir, i.e. HDF5).
if(NOT TARGET ganglion::nir)
  return()
endif()
add_executable(ganglion_nir_app main.cc)
target_link_libraries(ganglion_nir_app PRIVATE ganglion::cli ganglion::nir ganglion::circuit ganglion::kernels ganglion::runtime ganglion_warnings)
target_compile_definitions(ganglion_nir_app PRIVATE GANGLION_VERSION="${PROJECT_VERSION}")
set_target_properties(ganglion_nir_app PROPERTIES OUTPUT_NAME ganglion-nir RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
install(TARGETS ganglion_nir_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
ganglion_man_page(ganglion_nir_app ganglion-nir "show NIR graph files and write circuits as NIR graphs" --help-option=--help-all)

if(GANGLION_BUILD_TESTS)
  add_test(NAME ganglion_nir.convert_circuit
           COMMAND ganglion_nir_app convert ${PROJECT_SOURCE_DIR}/tests/data/circuits/nir_chain.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/nir_chain.nir --dt 1e-3)
  set_tests_properties(ganglion_nir.convert_circuit PROPERTIES LABELS nir
                       PASS_REGULAR_EXPRESSION "3 groups, 3 projections, 1 Output node")
  add_test(NAME ganglion_nir.show_converted
           COMMAND ganglion_nir_app show ${CMAKE_CURRENT_BINARY_DIR}/nir_chain.nir)
  set_tests_properties(ganglion_nir.show_converted PROPERTIES LABELS nir DEPENDS ganglion_nir.convert_circuit
                       PASS_REGULAR_EXPRESSION "exc->out.delay  Delay")
  # Each command has its own --help (exit 0, stdout); usage errors are exit 2 in the one form (apps/common/cli.h).
  ganglion_exit_test(ganglion_nir.show_help ganglion_nir_app 0 stdout
    "^prints the graph's NIR version.*\nUsage: ganglion-nir show \\[OPTIONS\\] FILE\\.nir\n.*FILE\\.nir REQUIRED +the graph.*\nExit codes: 0 ok, 2 usage error, 3 a file was rejected \\(the message names it and what was expected\\)\\."
    show --help)
  ganglion_exit_test(ganglion_nir.convert_help ganglion_nir_app 0 stdout
    "^writes a circuit of NIR neurons as a NIR graph .*\nUsage: ganglion-nir convert \\[OPTIONS\\] IN OUT\n.*--dt SECONDS REQUIRED .*--output GROUP .*--integration METHOD.*\nExit codes: 0 ok, 2 usage error, 3 a file was rejected \\(the message names it and what was expected\\)\\."
    convert --help)
  ganglion_exit_test(ganglion_nir.requires_a_command ganglion_nir_app 2 stderr
    [[^ganglion-nir: A subcommand is required \(see ganglion-nir --help\)]])
  ganglion_exit_test(ganglion_nir.convert_rejects_a_step_outside_the_range ganglion_nir_app 2 stderr
    [[^ganglion-nir: --dt: expected a number in \(0, 1000000\], got '0' \(see ganglion-nir convert --help\)]]
    convert a.yaml b.nir --dt 0)
  ganglion_exit_test(ganglion_nir.convert_refuses_circuit_flags_for_a_nir_file ganglion_nir_app 2 stderr
    [[^ganglion-nir: --output and --set apply to converting a circuit, not a NIR file \(see ganglion-nir convert --help\)]]
    convert a.nir b.yaml --dt 1e-4 --output exc)
  ganglion_exit_test(ganglion_nir.convert_rejects_an_unknown_reset ganglion_nir_app 2 stderr
    [[^ganglion-nir: --reset: expected value or subtract, got 'zero' \(see ganglion-nir convert --help\)]]
    convert a.nir b.yaml --dt 1e-4 --reset zero)
  add_test(NAME ganglion_nir.convert_rejects_cuba_lif
           COMMAND ganglion_nir_app convert ${PROJECT_SOURCE_DIR}/examples/circuits/cuba_small.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/cuba_small.nir --dt 1e-4)
  set_tests_properties(ganglion_nir.convert_rejects_cuba_lif PROPERTIES LABELS nir
                       PASS_REGULAR_EXPRESSION "group '[a-z_]+': field 'model': 'cuba_lif' has no NIR equivalent")
endif()
