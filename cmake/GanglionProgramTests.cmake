# Tests of a program's command line: its exit code and what it prints on one stream.
#
#   ganglion_exit_test(NAME TARGET EXIT STREAM REGEX ARG...)
#       runs TARGET (through the emulator in a cross build) with the ARGs, each one word, and passes when it
#       exits with EXIT and what it printed on STREAM (stdout or stderr; the other stream is discarded) matches
#       REGEX followed by the end of that output: "^prog: --ticks: ... \\(see prog --help\\)" proves the whole
#       refusal went to stderr.
function(ganglion_exit_test name target exit stream regex)
  ganglion_host_command(${target} command)
  set(args "")
  foreach(arg ${ARGN})
    string(APPEND args " '${arg}'")
  endforeach()
  if(stream STREQUAL "stderr")
    set(redirect "2>&1 >/dev/null")
  elseif(stream STREQUAL "stdout")
    set(redirect "2>/dev/null")
  else()
    message(FATAL_ERROR "ganglion_exit_test(${name}): STREAM is stdout or stderr, not '${stream}'")
  endif()
  add_test(NAME ${name} COMMAND sh -c "'${command}'${args} ${redirect}; echo \"exit=$?\"")
  set_tests_properties(${name} PROPERTIES LABELS apps PASS_REGULAR_EXPRESSION "${regex}\nexit=${exit}\n$")
endfunction()
