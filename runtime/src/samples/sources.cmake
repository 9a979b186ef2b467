# Sample sets: generated (deterministic) and CSV files. Included from runtime/CMakeLists.txt.
add_library(facet_samples STATIC
  ${CMAKE_CURRENT_LIST_DIR}/generate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv.cpp)
add_library(facet::samples ALIAS facet_samples)
target_include_directories(facet_samples PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime/include>
  $<INSTALL_INTERFACE:include>)
# The generator's output must be the same bits everywhere: no fused multiply-add.
target_compile_options(facet_samples PRIVATE -ffp-contract=off)
