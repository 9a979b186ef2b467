# Fault injection through the command line: damaged cache entries, kill -9 during emit and
# check, concurrent checks of one new file, unreadable imports, absurd counts.
add_executable(facet_faults_tests faults_test.cpp)
target_link_libraries(facet_faults_tests PRIVATE GTest::gtest_main)
add_dependencies(facet_faults_tests facet)
target_compile_definitions(facet_faults_tests PRIVATE FACET_BINARY="$<TARGET_FILE:facet>"
                           FACET_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
gtest_discover_tests(facet_faults_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
