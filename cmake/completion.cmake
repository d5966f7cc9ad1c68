# cmake -DEXE=path/to/pgbench -DSHELL=bash|zsh|fish -DOUT=file -P completion.cmake: that shell's
# completion script, from `pgbench completion SHELL` (which generates it from the command-line
# definition).
execute_process(COMMAND ${EXE} completion ${SHELL} OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUT})
  message(FATAL_ERROR "${EXE} completion ${SHELL} failed (${rc})")
endif()
