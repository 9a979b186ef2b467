# The Google Benchmark suite: every facet figure beside a hand-written baseline measured in the
# same run (README.md, Speed). Each bench/*.cpp is one family of benchmarks; they link into one
# executable, `facet_benchmarks`. CI runs it only as a smoke test (Bench.Smoke): no timings are
# asserted anywhere.
if(NOT TARGET benchmark::benchmark)
  message(STATUS "facet: Google Benchmark not found; bench/ is not built")
  return()
endif()

file(GLOB FACET_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# pin_vulkan_libraries: lavapipe's per-instance leak stays named for LeakSanitizer (lsan.supp).
add_executable(facet_benchmarks ${FACET_BENCH_SOURCES}
                                ${PROJECT_SOURCE_DIR}/tests/support/pin_vulkan_libraries.cpp)
target_include_directories(facet_benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facet_benchmarks PRIVATE facet::check facet::cpu facet::vulkan facet::spirv
                      facet::samples facet::judge facet::generator facet::stdlib_spirv
                      benchmark::benchmark Threads::Threads)
# The hand baselines are compiled as a user would compile a hot loop: -O3 for the host.
target_compile_options(facet_benchmarks PRIVATE -O3 -march=native)

add_test(NAME Bench.Smoke
         COMMAND facet_benchmarks --smoke --benchmark_min_time=0.001)
set_tests_properties(Bench.Smoke PROPERTIES TIMEOUT 300 LABELS bench ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
# The hand-written shaders (bench/hand/*.comp) are read and compiled at run time; the hand
# Vulkan host links the loader directly (facet's runner opens it with dlopen).
target_compile_definitions(facet_benchmarks PRIVATE
                           FACET_BENCH_HAND_DIR="${CMAKE_CURRENT_SOURCE_DIR}/hand")
target_link_libraries(facet_benchmarks PRIVATE Vulkan::Vulkan)
