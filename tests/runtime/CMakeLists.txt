# Runtime: SPIR-V compilation and the Vulkan compute runner (on lavapipe).
add_executable(facet_runtime_tests
  spirv_test.cpp
  vulkan_test.cpp
  parts_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/pin_vulkan_libraries.cpp)
target_link_libraries(facet_runtime_tests PRIVATE
  facet::spirv facet::vulkan GTest::gtest_main ${CMAKE_DL_LIBS})
include(GoogleTest)
gtest_discover_tests(facet_runtime_tests
  DISCOVERY_TIMEOUT 30
  PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
