# The command line as build systems use it: `facet emit --print-outputs`, `--depfile`, unchanged
# outputs left alone, `--option=value`.
add_executable(facet_cli_tests cli_test.cpp)
target_include_directories(facet_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(facet_cli_tests PRIVATE GTest::gtest_main)
add_dependencies(facet_cli_tests facet)
target_compile_definitions(facet_cli_tests PRIVATE FACET_BINARY="$<TARGET_FILE:facet>"
                           FACET_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
gtest_discover_tests(facet_cli_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
target_link_libraries(facet_cli_tests PRIVATE nlohmann_json::nlohmann_json)

add_test(NAME Docs.TermReferenceIsCurrent
         COMMAND ${CMAKE_COMMAND} -DFACET=$<TARGET_FILE:facet>
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/terms.md -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_current.cmake)

# `facet export`: JSON round trip, MaterialX document rules, glTF mapping, all or nothing.
add_executable(facet_export_tests export_test.cpp)
target_include_directories(facet_export_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(facet_export_tests PRIVATE GTest::gtest_main facet::generator
                      nlohmann_json::nlohmann_json)
add_dependencies(facet_export_tests facet)
target_compile_definitions(facet_export_tests PRIVATE FACET_BINARY="$<TARGET_FILE:facet>"
                           FACET_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
gtest_discover_tests(facet_export_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")

# MaterialX's own validation (the npm package @needle-tools/materialx, MaterialX compiled to
# WebAssembly, installed into the build folder on first run); skipped without node or npm.
add_test(NAME Export.MaterialXValidates
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/materialx_validate.sh $<TARGET_FILE:facet>
                 ${PROJECT_BINARY_DIR}/npm ${PROJECT_SOURCE_DIR}/tests/in/plastic.facet
                 ${CMAKE_CURRENT_SOURCE_DIR}/materialx_validate.cjs)
set_tests_properties(Export.MaterialXValidates PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# `facet report` in headless Chromium: no console message, every picture loads (the page's own
# check), a removed picture is noticed; the screenshot is left in the build folder.
add_test(NAME Report.OpensInChromiumWithEveryPicture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh $<TARGET_FILE:facet>
                 ${CMAKE_CURRENT_SOURCE_DIR}/report_small.facet ${PROJECT_BINARY_DIR}/report-test)
set_tests_properties(Report.OpensInChromiumWithEveryPicture PROPERTIES SKIP_RETURN_CODE 77
                     TIMEOUT 300)
