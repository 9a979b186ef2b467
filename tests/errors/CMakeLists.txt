# The error corpus: every tests/errors/*.facet is a malformed file whose first line says where
# the error is and what it says (see error_corpus_test.cpp). imports/ holds the files that the
# import cases import, several/ a file with several mistakes (ErrorRecovery); they are not
# cases themselves.
add_executable(facet_error_tests error_corpus_test.cpp)
target_link_libraries(facet_error_tests PRIVATE facet::generator GTest::gtest_main)
target_include_directories(facet_error_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(facet_error_tests facet)
target_compile_definitions(facet_error_tests PRIVATE
  FACET_ERRORS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  FACET_BINARY="$<TARGET_FILE:facet>")
gtest_discover_tests(facet_error_tests DISCOVERY_MODE PRE_TEST)
