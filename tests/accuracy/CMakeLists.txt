# The exact reference, the accuracy rewrites and the avoidable-error judgement (issue 9).
add_executable(facet_accuracy_tests accuracy_test.cpp)
target_link_libraries(facet_accuracy_tests PRIVATE facet::judge facet::samples facet::cpu GTest::gtest_main)
gtest_discover_tests(facet_accuracy_tests DISCOVERY_MODE PRE_TEST)
