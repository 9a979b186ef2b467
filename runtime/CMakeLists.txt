# Running and judging: SPIR-V compilation, Vulkan and CPU runners, samples, comparison. Depends on
# generator/ only; nothing here includes lab/ or cli/ (tests/layering enforces it).

# GLSL -> SPIR-V (glslang), validation and optimization (SPIRV-Tools).
add_library(facet_spirv STATIC
  src/spirv/compile.cpp
  src/spirv/target.cpp
  src/spirv/tools.cpp)
add_library(facet::spirv ALIAS facet_spirv)
target_include_directories(facet_spirv PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(facet_spirv PUBLIC facet::generator PRIVATE
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  SPIRV-Tools-opt SPIRV-Tools-static)
# glslang is built without RTTI, which UBSan's vptr check needs for glslang's classes.
if(FACET_SANITIZE)
  set_source_files_properties(src/spirv/compile.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

# The standard library's shaders compiled at build time (runtime/tools/embed_stdlib_spirv.cpp),
# which compileGlsl returns for the same source (spirv.h, PrebuiltModule). An object library:
# its table registers itself from a static object, which a static library's linking would drop.
# The `facet` executable, the benchmarks and the check tests link it.
add_executable(facet-embed-stdlib-spirv tools/embed_stdlib_spirv.cpp)
target_link_libraries(facet-embed-stdlib-spirv PRIVATE facet::spirv facet::generator)
set(FACET_STDLIB_SPIRV ${PROJECT_BINARY_DIR}/stdlib/spirv/facet_stdlib_spirv.cpp)
add_custom_command(OUTPUT ${FACET_STDLIB_SPIRV}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/stdlib/spirv
  # glslang's process-wide tables are never freed (compile.cpp): no leak report at build time.
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
          $<TARGET_FILE:facet-embed-stdlib-spirv> ${FACET_STDLIB_SPIRV}
  DEPENDS facet-embed-stdlib-spirv
  COMMENT "Compiling the standard library's shaders to SPIR-V (facet-embed-stdlib-spirv)")
add_library(facet_stdlib_spirv OBJECT ${FACET_STDLIB_SPIRV})
add_library(facet::stdlib_spirv ALIAS facet_stdlib_spirv)
target_link_libraries(facet_stdlib_spirv PRIVATE facet::spirv)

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
target_link_libraries(facet_vulkan PRIVATE facet::generator facet::samples Vulkan::Headers ${CMAKE_DL_LIBS})

# Sample sets: deterministic generation and CSV files.
add_library(facet_samples STATIC src/samples/generate.cpp src/samples/csv.cpp src/samples/sweep.cpp
  src/samples/memory.cpp)
add_library(facet::samples ALIAS facet_samples)
target_include_directories(facet_samples PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(facet_samples PUBLIC facet::generator)
# The generator's output must be the same bits everywhere: no fused multiply-add.
target_compile_options(facet_samples PRIVATE -ffp-contract=off)
# The stratified directions are computed a block at a time in loops for the vector unit (GCC 12
# vectorizes loops from -O3; -fno-trapping-math lets it turn the selects into blends). Neither
# changes a value: IEEE operations in source order, no contraction.
set_source_files_properties(src/samples/generate.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-trapping-math")

# The CPU runner: the standard library linked in, user files compiled into cached shared objects.
add_library(facet_cpu STATIC src/cpu/library.cpp src/cpu/run.cpp)
add_library(facet::cpu ALIAS facet_cpu)
target_include_directories(facet_cpu PUBLIC include ${PROJECT_SOURCE_DIR}/templates/cpp)
target_link_libraries(facet_cpu PUBLIC facet::samples Threads::Threads PRIVATE facet::stdlib_models ${CMAKE_DL_LIBS})
string(JOIN " " FACET_BUILTIN_CPU_FLAGS -O3 ${FACET_CPU_ARCH_FLAGS} -ffp-contract=off -fno-math-errno
            -fno-trapping-math)
target_compile_definitions(facet_cpu PRIVATE FACET_BUILTIN_CPU_ARCH="${FACET_CPU_ARCH}"
                           FACET_BUILTIN_CPU_FLAGS="${FACET_BUILTIN_CPU_FLAGS}")

# Judging: error bounds from the IR, per-sample comparison.
# The exact reference (exact.cpp, MPFR) and the accuracy judgement against it (accuracy.cpp).
add_library(facet_judge STATIC src/judge/bounds.cpp src/judge/compare.cpp src/judge/exact.cpp
            src/judge/accuracy.cpp)
add_library(facet::judge ALIAS facet_judge)
target_include_directories(facet_judge PUBLIC include ${PROJECT_SOURCE_DIR}/templates/cpp)
target_link_libraries(facet_judge PUBLIC facet::generator PRIVATE facet::stdlib_bounds facet_mpfr)
# The comparison's blocks of plain values (compare.cpp, plainBlock) are loops for the vector unit,
# as the sample generator's are: -O3 vectorizes them, and neither flag changes a value.
set_source_files_properties(src/judge/compare.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-trapping-math")

# facet check / facet eval: the backends run side by side and judged.
add_library(facet_check STATIC src/check/check.cpp src/check/report.cpp src/check/chart.cpp
            src/check/accuracy_report.cpp src/check/transcendentals.cpp)
add_library(facet::check ALIAS facet_check)
target_include_directories(facet_check PUBLIC include)
target_link_libraries(facet_check PUBLIC facet::judge facet::cpu facet::vulkan facet::spirv facet::samples
                      facet::generator PRIVATE nlohmann_json::nlohmann_json)

# facet bench: the backends timed, beside the hand-written baselines of bench/hand/.
add_library(facet_bench STATIC src/bench/bench.cpp src/bench/chart.cpp src/bench/hand_standard.cpp)
# The hand-written baseline compiled as the CPU backend's code is (FACET_BUILTIN_CPU_FLAGS).
set_source_files_properties(src/bench/hand_standard.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;${FACET_CPU_ARCH_FLAGS};-fno-trapping-math")
add_library(facet::bench ALIAS facet_bench)
target_include_directories(facet_bench PUBLIC include PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(facet_bench PUBLIC facet::check PRIVATE nlohmann_json::nlohmann_json
                      Threads::Threads)

# Scenes (docs/SCENES.md): each material's variants measured over the scene's domain, the
# cheapest inside the budget chosen; `facet emit|check|bench --scene`.
add_library(facet_scene STATIC src/scene/scene.cpp)
add_library(facet::scene ALIAS facet_scene)
target_include_directories(facet_scene PUBLIC include)
target_link_libraries(facet_scene PUBLIC facet::check facet::judge facet::spirv facet::samples
                      facet::generator PRIVATE nlohmann_json::nlohmann_json)
