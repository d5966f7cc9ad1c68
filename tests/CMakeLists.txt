file(GLOB PGBENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# A build that runs only some of the suite compiles only their files (the tsan preset: the
# thread pool's and the determinism tests, in test_learn.cpp and test_jobs.cpp).
set(PGBENCH_TEST_FILES "" CACHE STRING "Test files to build, as stems (test_learn;...); empty: all")
if(PGBENCH_TEST_FILES)
  set(PGBENCH_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
  foreach(stem ${PGBENCH_TEST_FILES})
    list(APPEND PGBENCH_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.cpp)
  endforeach()
endif()
add_executable(pgbench_tests ${PGBENCH_TEST_SOURCES})
target_compile_options(pgbench_tests PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_tests PRIVATE pgbench_core Catch2::Catch2)
target_compile_definitions(pgbench_tests PRIVATE PGBENCH_EXE="$<TARGET_FILE:pgbench>"
                                                 PGBENCH_PRESETS_DIR="${CMAKE_SOURCE_DIR}/presets"
                                                 PGBENCH_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                 PGBENCH_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
add_dependencies(pgbench_tests pgbench)

# One CTest test per Catch2 test case; cases tagged [slow] also get the CTest label `slow`
# (the sanitizer runs skip them with -LE slow).
include(Catch)
catch_discover_tests(pgbench_tests TEST_SPEC "~[slow]")
catch_discover_tests(pgbench_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow)
