# GoogleTest suites per stage; snapshot tests (tests/in -> tests/out/<target>); the error
# corpus; fuzz targets. Every suite is registered with CTest.
include(GoogleTest)

# Code whose target_clones the host picks at run time (one clone per instruction set): its
# sources built again alone for each other ISA, x86-64 baseline (SSE2) and x86-64-v3 (AVX2), the
# clones off by `define`, as a test executable facet_<name>_<isa>_tests with the ISA as its
# tests' prefix. GCC on x86-64 only, and not under the sanitizers (which turn the clones off).
function(facet_add_isa_tests name define)
  if(NOT (CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64"
          AND NOT FACET_SANITIZE))
    return()
  endif()
  foreach(isa x86-64 x86-64-v3)
    string(REPLACE "-" "_" suffix ${isa})
    set(target facet_${name}_${suffix}_tests)
    add_executable(${target} ${ARGN})
    target_link_libraries(${target} PRIVATE facet::generator GTest::gtest_main)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/runtime/include
                               ${PROJECT_SOURCE_DIR}/templates/cpp)
    target_compile_definitions(${target} PRIVATE ${define})
    target_compile_options(${target} PRIVATE -O3 -march=${isa} -ffp-contract=off
      -fno-trapping-math)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 30 TEST_PREFIX "${isa}.")
  endforeach()
endfunction()

foreach(suite generator terms errors fuzz runtime samples check scene lab traits layering faults mutation cli
              package accuracy)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
