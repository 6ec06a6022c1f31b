# Install and export: the "development" component (static libraries, headers, the CMake package) that
# find_package(ganglion) and out-of-tree plug-ins use; the shipped data is in the default component
# (cmake/GanglionData.cmake). Included from the top level
# once every target exists. ganglion_warnings is not exported: the libraries link it only in the build tree.
include(CMakePackageConfigHelpers)
set(ganglion_export_targets ganglion_runtime)
foreach(lib ganglion_kernels ganglion_circuit)
  if(TARGET ${lib})
    list(APPEND ganglion_export_targets ${lib})
  endif()
endforeach()
install(TARGETS ${ganglion_export_targets} EXPORT ganglionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ganglion)
foreach(dir runtime kernels)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ganglion/${dir} COMPONENT development FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT ganglionTargets NAMESPACE ganglion:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ganglion
        COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ganglionConfig.cmake.in ${PROJECT_BINARY_DIR}/ganglionConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ganglion)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ganglionConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ganglionConfig.cmake ${PROJECT_BINARY_DIR}/ganglionConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ganglion COMPONENT development)
# The out-of-tree build compiles a plug-in for the host and runs ganglion-run directly: native builds only.
if(GANGLION_BUILD_TESTS AND TARGET ganglion_run AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME ganglion.find_package_out_of_tree
           COMMAND ${PROJECT_SOURCE_DIR}/tests/install/find_package_test.sh
                   ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:ganglion_run>)
  set_tests_properties(ganglion.find_package_out_of_tree PROPERTIES LABELS install TIMEOUT 900)
endif()
