# Writes OUT (a header) with the source tree's git commit, "-dirty" appended when tracked files
# differ from it, or "unknown" outside a git checkout. Run at every build (not only at
# configure time), and rewrites OUT only when its text changes, so that a result file names
# the commit that built it without recompiling on every build.
#   cmake -DSOURCE_DIR=... -DOUT=... -P cmake/git_commit.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    string(APPEND commit "-dirty")
  endif()
endif()
set(text "#pragma once\n// Generated at build time by cmake/git_commit.cmake.\nnamespace pgbench::build {\ninline constexpr const char* kGitCommit = \"${commit}\";\n}  // namespace pgbench::build\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
