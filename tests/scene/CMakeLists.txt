# Scenes (docs/SCENES.md): variant lowering, the choice, emit --scene and check --scene.
add_executable(facet_scene_tests scene_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/pin_vulkan_libraries.cpp)
target_link_libraries(facet_scene_tests PRIVATE facet::scene GTest::gtest_main)
add_dependencies(facet_scene_tests facet)
target_compile_definitions(facet_scene_tests PRIVATE FACET_BINARY="$<TARGET_FILE:facet>"
                           FACET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(facet_scene_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp")
