# ganglion-run — runs a circuit file: ganglion-run CIRCUIT --ticks N --out DIR [...]
add_executable(ganglion_run main.cc)
target_link_libraries(ganglion_run PRIVATE ganglion::circuit ganglion::kernels ganglion::runtime ganglion_warnings)
target_compile_definitions(ganglion_run PRIVATE GANGLION_VERSION="${PROJECT_VERSION}")
# MODEL.nir runs through ganglion::nir when the build has it (kernels/nir needs HDF5).
if(TARGET ganglion::nir)
  target_link_libraries(ganglion_run PRIVATE ganglion::nir)
  target_compile_definitions(ganglion_run PRIVATE GANGLION_HAVE_NIR=1)
endif()
# Plug-ins resolve ganglion's symbols against the executable's, so there is one copy of the runtime.
set_target_properties(ganglion_run PROPERTIES
  OUTPUT_NAME ganglion-run
  ENABLE_EXPORTS ON
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
install(TARGETS ganglion_run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(GANGLION_BUILD_TESTS)
  # Every example circuit runs through the program and writes its run folder.
  file(GLOB example_circuits CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/circuits/*.yaml)
  foreach(circuit ${example_circuits})
    get_filename_component(stem ${circuit} NAME_WE)
    add_test(NAME ganglion_run.example.${stem}
             COMMAND ganglion_run ${circuit} --ticks 200 --seed 3 --threads 2 --out ${CMAKE_CURRENT_BINARY_DIR}/runs/${stem})
    set_tests_properties(ganglion_run.example.${stem} PROPERTIES LABELS apps PASS_REGULAR_EXPRESSION "total")
  endforeach()
  add_test(NAME ganglion_run.rejects_unknown_flag COMMAND ganglion_run x.yaml --tick 3)
  set_tests_properties(ganglion_run.rejects_unknown_flag PROPERTIES LABELS apps WILL_FAIL ON)
  add_test(NAME ganglion_run.plugin_model
           COMMAND ganglion_run ${PROJECT_SOURCE_DIR}/tests/data/circuits/izhikevich_rs.yaml --ticks 100
                   --out ${CMAKE_CURRENT_BINARY_DIR}/runs/izhikevich
                   --plugin $<TARGET_FILE_DIR:ganglion_run>/../examples/izhikevich_plugin/libizhikevich_plugin.so)
  set_tests_properties(ganglion_run.plugin_model PROPERTIES LABELS apps PASS_REGULAR_EXPRESSION "total")
endif()
