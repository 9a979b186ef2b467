# tests/lab — the accuracy and stability lab (issue 4): one executable over every suite file
# that exists (stability_test.cpp, energy_test.cpp).
set(FACET_LAB_TEST_SOURCES)
foreach(f stability_test.cpp energy_test.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND FACET_LAB_TEST_SOURCES ${f})
  endif()
endforeach()
if(FACET_LAB_TEST_SOURCES)
  add_executable(facet_lab_tests ${FACET_LAB_TEST_SOURCES})
  target_link_libraries(facet_lab_tests PRIVATE facet::lab GTest::gtest_main)
  gtest_discover_tests(facet_lab_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
endif()
