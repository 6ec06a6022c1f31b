# Section 1 man pages for the installed programs, made by Debian's help2man from each program's --help and
# --version output, so that a page says what its program says. Built, installed and packaged with the program
# (share/man/man1/NAME.1.gz). A cross build runs the program through its emulator (cmake/GanglionEmulator.cmake).
# Without help2man, or in a sanitizer build (whose programs nobody installs), no page is made.
#
#   ganglion_man_page(TARGET NAME "one-line description" [HELP2MAN_OPTION]...)   a program with commands
#       passes --help-option=--help-all, so that its page has every command's flags
#   ganglion_script_man_page(SCRIPT NAME "one-line description")   a script of the source tree, which
#       help2man runs for its --help; the version is the project's (scripts have no --version of their own)
find_program(GANGLION_HELP2MAN help2man)
find_program(GANGLION_GZIP gzip)
if(GANGLION_HELP2MAN AND GANGLION_GZIP AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(GANGLION_MAN_PAGES ON)
else()
  set(GANGLION_MAN_PAGES OFF)
  if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    message(STATUS "ganglion: no man pages (help2man not found; apt-get install help2man)")
  endif()
endif()

# NAME.1.gz from help2man's run of `command` (a list: the program and its arguments), remade when `depends`
# changes; `options` are help2man's extra options.
function(ganglion_help2man_page name description depends options command)
  set(page ${PROJECT_BINARY_DIR}/man/${name}.1)
  add_custom_command(OUTPUT ${page}.gz
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
                     COMMAND ${GANGLION_HELP2MAN} --no-info --section=1 --name=${description} ${options}
                             --output=${page} ${command}
                     COMMAND ${GANGLION_GZIP} -9nf ${page}
                     DEPENDS ${depends}
                     COMMENT "man page ${name}.1 (help2man)"
                     VERBATIM)
  add_custom_target(${name}_man_page ALL DEPENDS ${page}.gz)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endfunction()

function(ganglion_man_page target name description)
  if(GANGLION_MAN_PAGES)
    ganglion_host_command(${target} command)
    ganglion_help2man_page(${name} ${description} ${target} "${ARGN}" ${command})
  endif()
endfunction()

function(ganglion_script_man_page script name description)
  if(GANGLION_MAN_PAGES)
    ganglion_help2man_page(${name} ${description} ${script} --version-string=${PROJECT_VERSION} ${script})
  endif()
endfunction()
