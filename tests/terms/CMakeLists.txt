# tests/terms — the standard term library (templates/terms/*.facet), generated float and
# double C++ against an independent long double reference (term_reference.h) on
# deterministic samples of each term's domain (term_domain.h).
#
# facet::stdlib_cpp is the generated C++ of the standard library: it provides the include
# path of facet_stdlib.h and GLM.
if(NOT TARGET facet::stdlib_cpp)
  message(FATAL_ERROR "tests/terms needs the target facet::stdlib_cpp (the generated facet_stdlib.h); "
                      "define it before add_subdirectory(terms)")
endif()

add_executable(facet_term_tests term_test.cpp model_test.cpp)
target_include_directories(facet_term_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facet_term_tests PRIVATE facet::stdlib_cpp GTest::gtest_main)

include(GoogleTest)
gtest_discover_tests(facet_term_tests)
