# ganglion-cuba — runs the CUBA benchmark network and prints its counts, timing and energy report.
add_executable(ganglion_cuba main.cc)
target_link_libraries(ganglion_cuba PRIVATE ganglion::kernels ganglion::runtime ganglion::mpi ganglion_warnings)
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
  add_test(NAME ganglion_cuba.rejects_unknown_flag COMMAND ganglion_cuba --second 1)
  set_tests_properties(ganglion_cuba.rejects_unknown_flag PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "unknown flag '--second'")
  add_test(NAME ganglion_cuba.rejects_bad_seconds COMMAND ganglion_cuba --seconds -1)
  set_tests_properties(ganglion_cuba.rejects_bad_seconds PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "--seconds")
  add_test(NAME ganglion_cuba.rejects_threads_past_the_bound COMMAND ganglion_cuba --threads 100000)
  set_tests_properties(ganglion_cuba.rejects_threads_past_the_bound PROPERTIES
    LABELS apps
    PASS_REGULAR_EXPRESSION "--threads: expected an integer in \\[1, 256\\], got '100000'")
  # Exit status 2 on a usage error (PASS_REGULAR_EXPRESSION alone ignores the status).
  # A cross build runs the program through its emulator (qemu), which the script cannot find by itself.
  string(JOIN " " cuba_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
  add_test(NAME ganglion_cuba.usage_error_exits_2
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:ganglion_cuba> -DEXPECTED=2 "-DEMULATOR=${cuba_emulator}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(ganglion_cuba.usage_error_exits_2 PROPERTIES LABELS apps)
endif()
