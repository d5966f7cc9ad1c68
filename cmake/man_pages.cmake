# cmake -DHELP2MAN=... -DEXE=path/to/pgbench -DVERSION=0.1.0 -DDIR=out -P man_pages.cmake
# The man pages, from the built binary's own help by help2man: pgbench(1) from `pgbench --help`,
# and pgbench-CMD(1) from `pgbench CMD --help` for every subcommand that `pgbench help` lists
# (as git's pages are), gzipped as Debian installs them. Run at build time, so that the pages
# always describe the binary they ship with.
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${EXE} help OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} help failed (${rc})")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(commands)
set(see_also)
foreach(line IN LISTS lines)
  if(line MATCHES "^  ([a-z]+)   *(.*)$" AND NOT CMAKE_MATCH_1 STREQUAL "completion")
    list(APPEND commands ${CMAKE_MATCH_1})
    set(desc_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
    string(APPEND see_also ".BR pgbench-${CMAKE_MATCH_1} (1),\n")
  endif()
endforeach()
if(NOT commands)
  message(FATAL_ERROR "${EXE} help listed no commands")
endif()

function(page prog name out include)
  execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --version-string=${VERSION} --name=${name}
                          --include=${include} --output=${out} ${prog}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "help2man failed for ${prog} (${rc})")
  endif()
  execute_process(COMMAND gzip -9nf ${out} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gzip ${out} failed")
  endif()
endfunction()

set(main_include ${DIR}/pgbench.h2m)
file(WRITE ${main_include}
     "[NOTES]\nPostgreSQL ships another program named pgbench (a database benchmark, /usr/bin/pgbench in "
     "postgresql-client-common). This one is the policy search benchmark; \\fBpgbench \\-\\-version\\fR says which "
     "one runs. Whichever bin folder comes first on PATH wins: see docs/install.md.\n"
     "[SEE ALSO]\n${see_also}.BR bash (1)\n\nThe full documentation is in PREFIX/share/doc/pgbench, PREFIX being the folder that holds the binary's bin/ (/opt/pgbench for the Debian package, /usr/local for cmake \\-\\-install).\n")
page(${EXE} "policy search benchmark: policy-gradient methods and their successors on the cart-pole and beyond"
     ${DIR}/pgbench.1 ${main_include})
foreach(cmd IN LISTS commands)
  # a wrapper named pgbench-CMD, so that help2man titles the page pgbench-CMD
  set(prog ${DIR}/pgbench-${cmd})
  file(WRITE ${prog} "#!/bin/sh\nexec '${EXE}' ${cmd} \"$@\"\n")
  file(CHMOD ${prog} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  set(inc ${DIR}/pgbench-${cmd}.h2m)
  file(WRITE ${inc} "[SEE ALSO]\n.BR pgbench (1)\n")
  page(${prog} "${desc_${cmd}}" ${DIR}/pgbench-${cmd}.1 ${inc})
  file(REMOVE ${prog} ${inc})
endforeach()
file(REMOVE ${main_include})
