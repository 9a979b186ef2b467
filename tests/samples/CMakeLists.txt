# Sample sets: generation properties, CSV round trips and error positions.
add_executable(facet_samples_tests
  samples_test.cpp
  samples_csv_test.cpp
  samples_fast_test.cpp
  generate_reference.cpp)
target_link_libraries(facet_samples_tests PRIVATE facet::samples GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(facet_samples_tests DISCOVERY_TIMEOUT 30)
