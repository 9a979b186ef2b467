# The installed CMake package, used as a user would (examples/consumer): install facet into a
# scratch prefix, configure and build the consumer against it, edit the imported file, rebuild.
add_test(NAME Package.ConsumerBuildsAndRebuildsOnAnImportedEdit
         COMMAND ${CMAKE_COMMAND} -DFACET_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DFACET_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(Package.ConsumerBuildsAndRebuildsOnAnImportedEdit PROPERTIES TIMEOUT 600
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
