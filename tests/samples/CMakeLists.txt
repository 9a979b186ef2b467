# Sample sets: generation properties, CSV round trips and error positions.
add_executable(facet_samples_tests
  samples_test.cpp
  samples_csv_test.cpp
  samples_fast_test.cpp
  generate_reference.cpp)
target_link_libraries(facet_samples_tests PRIVATE facet::samples GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(facet_samples_tests DISCOVERY_TIMEOUT 30)

# The generator's vector blocks at each instruction set its target_clones dispatch to: the
# clones are not chosen at run time but by the host, so each is also built alone (no clones, the
# ISA fixed) and checked against the former generator bit for bit. x86-64 baseline (SSE2) and
# x86-64-v3 (AVX2) here; the host's (AVX-512 on this machine) is facet_samples_tests above.
facet_add_isa_tests(samples FACET_SAMPLES_NO_CLONES samples_fast_test.cpp generate_reference.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/samples/generate.cpp)
