# Every include points down the pipeline (generator <- runtime <- lab <- cli). The planted tree
# holds one upward include and one private one, so the check is seen to fail when it should.
add_test(NAME Layering.EveryIncludePointsDown
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME Layering.PlantedUpwardIncludeIsCaught
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/planted -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(Layering.PlantedUpwardIncludeIsCaught PROPERTIES
  PASS_REGULAR_EXPRESSION "up\\.cpp.*private\\.cpp")
