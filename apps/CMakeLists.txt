# The programs users run. Each app is added only once its folder exists, so a folder still being
# written does not break the build.
# The top level calls enable_testing() after this folder; apps' own add_test()s need it here too.
if(GANGLION_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(common)  # the command-line layer, before the programs that parse with it
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/CMakeLists.txt)
  add_subdirectory(dashboard)  # before the programs that serve it
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hexapod/CMakeLists.txt)
  add_subdirectory(hexapod)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cuba/CMakeLists.txt)
  add_subdirectory(cuba)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/energy/CMakeLists.txt)
  add_subdirectory(energy)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run/CMakeLists.txt)
  add_subdirectory(run)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/nir/CMakeLists.txt)
  add_subdirectory(nir)
endif()
