# Running and judging: SPIR-V compilation, Vulkan and CPU runners, samples, comparison.

# GLSL -> SPIR-V (glslang), validation and optimization (SPIRV-Tools).
add_library(facet_spirv STATIC
  src/spirv/compile.cpp
  src/spirv/tools.cpp)
add_library(facet::spirv ALIAS facet_spirv)
target_include_directories(facet_spirv PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(facet_spirv PRIVATE
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  SPIRV-Tools-opt SPIRV-Tools-static)
# glslang is built without RTTI, which UBSan's vptr check needs for glslang's classes.
if(FACET_SANITIZE)
  set_source_files_properties(src/spirv/compile.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

# Vulkan compute runner. The loader is dlopen'ed at run time: only the headers are needed here.
add_library(facet_vulkan STATIC
  src/vulkan/context.cpp
  src/vulkan/instance.cpp
  src/vulkan/kernel.cpp
  src/vulkan/loader.cpp
  src/vulkan/run.cpp)
add_library(facet::vulkan ALIAS facet_vulkan)
target_include_directories(facet_vulkan PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(facet_vulkan PRIVATE Vulkan::Headers ${CMAKE_DL_LIBS})
