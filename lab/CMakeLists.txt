# The accuracy and stability lab: the stability matrix and heat maps, energy (white furnace),
# reciprocity, approximations against physical references. Built on runtime/ (it runs the
# backends) and generator/; nothing here includes cli/ (tests/layering enforces it).
file(GLOB FACET_LAB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(facet_lab STATIC ${FACET_LAB_SOURCES})
add_library(facet::lab ALIAS facet_lab)
target_include_directories(facet_lab PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(PNG REQUIRED)
target_link_libraries(facet_lab PUBLIC facet::check PRIVATE nlohmann_json::nlohmann_json PNG::PNG)
target_compile_options(facet_lab PRIVATE -ffp-contract=off)  # deterministic sample generation
