# tests/lab — the accuracy and stability lab (issue 4).
add_executable(facet_lab_tests stability_test.cpp energy_test.cpp png_test.cpp render_test.cpp
  lobes_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/pin_vulkan_libraries.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(facet_lab_tests PRIVATE facet::lab GTest::gtest_main ZLIB::ZLIB)
gtest_discover_tests(facet_lab_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
