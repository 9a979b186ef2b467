# The accuracy and stability lab (issue 4): one library from every runtime/src/lab/*.cpp.
# Included from runtime/CMakeLists.txt.
file(GLOB FACET_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
add_library(facet_lab STATIC ${FACET_LAB_SOURCES})
add_library(facet::lab ALIAS facet_lab)
target_include_directories(facet_lab PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(facet_lab PUBLIC facet::check PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(facet_lab PRIVATE -ffp-contract=off)  # deterministic sample generation
