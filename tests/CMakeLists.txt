file(GLOB PGBENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(pgbench_tests ${PGBENCH_TEST_SOURCES})
target_compile_options(pgbench_tests PRIVATE ${PGBENCH_WARNINGS})
target_link_libraries(pgbench_tests PRIVATE pgbench_core Catch2::Catch2)
target_compile_definitions(pgbench_tests PRIVATE PGBENCH_EXE="$<TARGET_FILE:pgbench>"
                                                 PGBENCH_PRESETS_DIR="${CMAKE_SOURCE_DIR}/presets"
                                                 PGBENCH_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(pgbench_tests pgbench)

# One CTest test per Catch2 test case; cases tagged [slow] also get the CTest label `slow`
# (the sanitizer runs skip them with -LE slow).
include(Catch)
catch_discover_tests(pgbench_tests TEST_SPEC "~[slow]")
catch_discover_tests(pgbench_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow)
