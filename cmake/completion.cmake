# cmake -DEXE=path/to/pgbench -DOUT=file -P completion.cmake: the bash completion script, from
# `pgbench completion bash` (which generates it from the command-line definition).
execute_process(COMMAND ${EXE} completion bash OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUT})
  message(FATAL_ERROR "${EXE} completion bash failed (${rc})")
endif()
