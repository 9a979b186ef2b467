# The compiler: lexer, parser, type checker, IR, passes, emitters (library facet_generator), and
# the build-time tool that emits the standard library. Nothing here depends on runtime/, lab/ or
# cli/ (tests/layering enforces it).

# The standard library and the scaffolding travel inside the binary.
file(GLOB_RECURSE FACET_TEMPLATE_FILES RELATIVE ${PROJECT_SOURCE_DIR}/templates CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/templates/terms/*.facet ${PROJECT_SOURCE_DIR}/templates/glsl/*.glsl
     ${PROJECT_SOURCE_DIR}/templates/cpp/*.h)
list(SORT FACET_TEMPLATE_FILES)
set(FACET_TEMPLATE_DEPS ${FACET_TEMPLATE_FILES})
list(TRANSFORM FACET_TEMPLATE_DEPS PREPEND ${PROJECT_SOURCE_DIR}/templates/)
set(FACET_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp)
string(REPLACE ";" "|" FACET_TEMPLATE_LIST "${FACET_TEMPLATE_FILES}")
add_custom_command(
  OUTPUT ${FACET_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DBASE=${PROJECT_SOURCE_DIR}/templates -DOUTPUT=${FACET_EMBEDDED}
          -DFILES=${FACET_TEMPLATE_LIST} -P ${PROJECT_SOURCE_DIR}/cmake/Embed.cmake
  DEPENDS ${FACET_TEMPLATE_DEPS} ${PROJECT_SOURCE_DIR}/cmake/Embed.cmake
  COMMENT "Embedding templates/ into the generator"
  VERBATIM)

add_library(facet_generator STATIC
  src/source.cpp src/lexer.cpp src/parser.cpp src/program.cpp src/builtins.cpp src/typecheck.cpp src/traits.cpp
  src/ir.cpp src/semantics.cpp src/lower.cpp src/passes.cpp src/rewrite_accuracy.cpp src/emit_common.cpp
  src/emit_glsl.cpp src/emit_cpp.cpp src/emit_bounds.cpp src/targets.cpp src/driver.cpp src/templates.cpp
  src/layout.cpp src/verify.cpp src/sweep.cpp
  src/files.cpp
  src/list.cpp
  src/suggest.cpp
  src/export_json.cpp src/export_materialx.cpp src/export_gltf.cpp
  ${FACET_EMBEDDED})
add_library(facet::generator ALIAS facet_generator)
target_include_directories(facet_generator PUBLIC include PRIVATE src ${PROJECT_SOURCE_DIR}/templates/cpp)
target_compile_definitions(facet_generator PUBLIC FACET_VERSION="${PROJECT_VERSION}")
target_link_libraries(facet_generator PRIVATE nlohmann_json::nlohmann_json)

# facet-emit-stdlib: the standard library for every generator target, at build time; the
# runtime's CPU runner links its C++ in.
add_executable(facet-emit-stdlib tools/emit_stdlib.cpp)
target_link_libraries(facet-emit-stdlib PRIVATE facet_generator)

# The standard library, generated at build time for the CPU runner and the tests:
# facet::stdlib_cpp gives the include paths of facet_stdlib.h (float) and facet_stdlib_double.h.
set(FACET_STDLIB_OUT ${PROJECT_BINARY_DIR}/stdlib)
add_custom_command(
  OUTPUT ${FACET_STDLIB_OUT}/cpp/facet_stdlib.h ${FACET_STDLIB_OUT}/cpp-double/facet_stdlib_double.h
         ${FACET_STDLIB_OUT}/glsl/facet_stdlib.glsl ${FACET_STDLIB_OUT}/cpp/facet_stdlib_abi.cpp
         ${FACET_STDLIB_OUT}/cpp-bounds/facet_stdlib_bounds.cpp
  COMMAND facet-emit-stdlib ${FACET_STDLIB_OUT}
  DEPENDS facet-emit-stdlib
  COMMENT "Generating the standard library (GLSL, C++ float, C++ double)"
  VERBATIM)
add_custom_target(facet_stdlib_generated DEPENDS ${FACET_STDLIB_OUT}/cpp/facet_stdlib.h
                                                 ${FACET_STDLIB_OUT}/cpp-double/facet_stdlib_double.h)
add_library(facet_stdlib_cpp INTERFACE)
add_library(facet::stdlib_cpp ALIAS facet_stdlib_cpp)
add_dependencies(facet_stdlib_cpp facet_stdlib_generated)
target_include_directories(facet_stdlib_cpp INTERFACE ${FACET_STDLIB_OUT}/cpp ${FACET_STDLIB_OUT}/cpp-double)

# The standard library's models compiled in, for the CPU runner (the ABI table of facet_abi.h).
add_library(facet_stdlib_models STATIC ${FACET_STDLIB_OUT}/cpp/facet_stdlib_abi.cpp)
add_library(facet::stdlib_models ALIAS facet_stdlib_models)
target_link_libraries(facet_stdlib_models PRIVATE facet_stdlib_cpp)
# Compiled as the CPU runner compiles a user's file (facet::rt::cpuCompileCommand): -O3 for the
# vector ISA of FACET_CPU_ARCH, -fno-trapping-math so that the horizon rule's select does not keep
# a division under a branch; -ffp-contract=off -fno-math-errno come from the project flags.
target_compile_options(facet_stdlib_models PRIVATE -O3 ${FACET_CPU_ARCH_FLAGS} -fno-trapping-math)

# The standard library's running error analysis compiled in (the cpp-bounds target), for
# `facet check`'s tolerances; a user's file gets its own in the CPU runner's cached library.
add_library(facet_stdlib_bounds STATIC ${FACET_STDLIB_OUT}/cpp-bounds/facet_stdlib_bounds.cpp)
add_library(facet::stdlib_bounds ALIAS facet_stdlib_bounds)
# -fno-trapping-math lets the loops with selects vectorize (no result changes: traps are off);
# the emitted functions carry target_clones for the host's vector unit.
option(FACET_QUICK_BOUNDS
  "Compile the standard library's bounds as one clone at -O1 (the same values, slower checks; for builds that regenerate the library often, such as tests/mutation/run.sh)" OFF)
if(FACET_QUICK_BOUNDS)
  # -O1 without clones: the same IEEE operations in the same order (-ffp-contract=off), so the
  # same bits; the file compiles in a fraction of the time.
  target_compile_options(facet_stdlib_bounds PRIVATE -O1 -fno-trapping-math -w)
else()
  target_compile_options(facet_stdlib_bounds PRIVATE -O3 -fno-trapping-math -w)
endif()
if(FACET_SANITIZE OR FACET_QUICK_BOUNDS)
  # Three clones of 0.7 MB of straight-line code under the sanitizers took over 90 minutes to
  # compile on 2 cores; one clone checks the same code.
  target_compile_definitions(facet_stdlib_bounds PRIVATE FACET_BOUNDS_NO_CLONES)
endif()
