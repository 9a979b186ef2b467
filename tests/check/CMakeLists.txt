add_executable(facet_check_tests check_test.cpp transcendental_test.cpp cli_test.cpp trust_test.cpp
  emitted_values_test.cpp grazing_test.cpp stream_test.cpp vulkan_speed_test.cpp
  cpu_speed_test.cpp hand_baseline_test.cpp bench_cli_test.cpp chart_cli_test.cpp
  compiled_bounds_test.cpp sweep_test.cpp compare_blocks_test.cpp prebuilt_spirv_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/pin_vulkan_libraries.cpp)
target_link_libraries(facet_check_tests PRIVATE facet::check facet::stdlib_cpp facet::stdlib_spirv
                      nlohmann_json::nlohmann_json GTest::gtest_main)
# The hand-written baselines of bench/ (hand_baseline_test.cpp checks they compute the model).
target_include_directories(facet_check_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
add_dependencies(facet_check_tests facet)
target_compile_definitions(facet_check_tests PRIVATE FACET_BINARY="$<TARGET_FILE:facet>"
                           FACET_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
                           FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(facet_check_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")

# The comparison's vector blocks at each instruction set its target_clones dispatch to (the host
# picks one at run time): compare.cpp built alone with the ISA fixed, x86-64 baseline (SSE2) and
# x86-64-v3 (AVX2), against the comparison value by value. AVX-512 here is facet_check_tests.
facet_add_isa_tests(compare FACET_COMPARE_NO_CLONES compare_blocks_test.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/judge/compare.cpp)
