# Programs that tests start themselves (std::system, sh -c). A cross build runs them through a host shell script
# that calls the emulator (qemu-user), because an emulated process cannot exec a foreign binary on its own.
#
#   ganglion_host_command(TARGET OUT_VAR)   OUT_VAR: the path to run TARGET by, here (the target's file natively)
function(ganglion_host_command target out_var)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    string(JOIN " " emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
    set(script ${CMAKE_BINARY_DIR}/emulated/${target})
    get_property(generated GLOBAL PROPERTY GANGLION_EMULATED_COMMANDS)
    if(NOT target IN_LIST generated)  # one script per target, whichever folder asks first
      file(GENERATE OUTPUT ${script}
           CONTENT "#!/bin/sh\nexec ${emulator} $<TARGET_FILE:${target}> \"$@\"\n"
           FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
      set_property(GLOBAL APPEND PROPERTY GANGLION_EMULATED_COMMANDS ${target})
    endif()
    set(${out_var} ${script} PARENT_SCOPE)
  else()
    set(${out_var} $<TARGET_FILE:${target}> PARENT_SCOPE)
  endif()
endfunction()
