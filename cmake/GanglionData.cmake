# Shipped data: the files programs find at run time through runtime/data_directory.h, installed to
# ${CMAKE_INSTALL_DATADIR}/ganglion/NAME. The build tree gets the same layout, <build>/share/ganglion/NAME as a
# link into the source tree, so a program run from <build>/apps (or a test from <build>/tests) finds it by its
# own location, exactly as an installed one does, and editing the source file needs no rebuild.
#   ganglion_shipped_data(NAME SOURCE [PROGRAM])  SOURCE a file or a folder; PROGRAM installs it executable.
set(GANGLION_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/share/ganglion)
function(ganglion_shipped_data name source)
  cmake_path(GET name PARENT_PATH parent)
  file(MAKE_DIRECTORY ${GANGLION_BUILD_DATA_DIR}/${parent})
  file(CREATE_LINK ${source} ${GANGLION_BUILD_DATA_DIR}/${name} SYMBOLIC)
  set(destination ${CMAKE_INSTALL_DATADIR}/ganglion/${parent})
  if(IS_DIRECTORY ${source})
    install(DIRECTORY ${source}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ganglion/${name})
  elseif("PROGRAM" IN_LIST ARGN)
    install(PROGRAMS ${source} DESTINATION ${destination})
  else()
    install(FILES ${source} DESTINATION ${destination})
  endif()
endfunction()
