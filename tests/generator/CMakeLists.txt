add_executable(facet_generator_tests
  passes_test.cpp builder_passes_test.cpp language_test.cpp golden_test.cpp emit_compile_test.cpp
  verify_test.cpp target_test.cpp)
target_link_libraries(facet_generator_tests PRIVATE facet::generator GTest::gtest_main)
target_include_directories(facet_generator_tests PRIVATE ${PROJECT_SOURCE_DIR}/templates/cpp)
add_dependencies(facet_generator_tests facet)
target_compile_definitions(facet_generator_tests PRIVATE
  FACET_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  FACET_BINARY="$<TARGET_FILE:facet>"
  FACET_GLSLANG_VALIDATOR="${FACET_GLSLANG_VALIDATOR}"
  FACET_CXX="${CMAKE_CXX_COMPILER}")
gtest_discover_tests(facet_generator_tests DISCOVERY_MODE PRE_TEST)
