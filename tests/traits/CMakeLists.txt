# tests/traits — term traits in the language: a user's own D, G and model, declared in a
# temporary .facet file only, get what a library term gets (list, emit, check, the stability
# matrix with its heat maps, D normalization, the D x G furnace, E(theta) charts).
add_executable(facet_traits_tests traits_test.cpp)
target_link_libraries(facet_traits_tests PRIVATE facet::generator nlohmann_json::nlohmann_json
  GTest::gtest_main)
add_dependencies(facet_traits_tests facet)
target_compile_definitions(facet_traits_tests PRIVATE FACET_BINARY="$<TARGET_FILE:facet>")
gtest_discover_tests(facet_traits_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
