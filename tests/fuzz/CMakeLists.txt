# libFuzzer targets (clang only): the `fuzz` preset builds the libraries with -fsanitize=fuzzer-no-link
# and ASan + UBSan, and these executables link the fuzzer's main. tests/fuzz/run.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GANGLION_BUILD_FUZZ needs clang (libFuzzer): use the fuzz preset")
endif()

add_executable(circuit_loader_fuzz circuit_loader_fuzz.cc)
target_link_libraries(circuit_loader_fuzz PRIVATE ganglion::circuit ganglion::kernels ganglion::runtime)
target_link_options(circuit_loader_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(checkpoint_reader_fuzz checkpoint_reader_fuzz.cc)
target_link_libraries(checkpoint_reader_fuzz PRIVATE ganglion::kernels ganglion::runtime)
target_link_options(checkpoint_reader_fuzz PRIVATE -fsanitize=fuzzer)

if(TARGET ganglion::nir)
  add_executable(nir_import_fuzz nir_import_fuzz.cc)
  target_link_libraries(nir_import_fuzz PRIVATE ganglion::nir ganglion::kernels ganglion::runtime)
  target_link_options(nir_import_fuzz PRIVATE -fsanitize=fuzzer)
endif()

# The hexapod run-folder resume, in process (hexapod_main); the shipped energy profiles from this build tree.
if(TARGET ganglion::hexapod_app)
  add_executable(run_folder_resume_fuzz run_folder_resume_fuzz.cc)
  target_link_libraries(run_folder_resume_fuzz PRIVATE ganglion::hexapod_app ganglion::runtime)
  target_compile_definitions(run_folder_resume_fuzz PRIVATE
    GANGLION_FUZZ_DATA_DIR="${PROJECT_BINARY_DIR}/share/ganglion")
  target_link_options(run_folder_resume_fuzz PRIVATE -fsanitize=fuzzer)
endif()
