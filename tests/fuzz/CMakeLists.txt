# Fuzzing the generator (see run.sh).
#
# facet_fuzz_smoke (always built, a CTest test): replays every seed and regression file and a
# few thousand deterministic mutations of them through LLVMFuzzerTestOneInput, in seconds.
#
# fuzz_parser (FACET_FUZZ=ON with clang only): the libFuzzer target, linked against a copy of the
# generator compiled with -fsanitize=fuzzer-no-link,address,undefined so that coverage and the
# sanitizers reach the library, not just the entry function.

# Seed folders, shared by the smoke test and run.sh.
set(FACET_FUZZ_SEED_DIRS
    ${PROJECT_SOURCE_DIR}/templates/terms
    ${PROJECT_SOURCE_DIR}/tests/in
    ${PROJECT_SOURCE_DIR}/tests/errors
    ${CMAKE_CURRENT_SOURCE_DIR}/seeds
    ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
string(REPLACE ";" "|" FACET_FUZZ_SEED_LIST "${FACET_FUZZ_SEED_DIRS}")

add_executable(facet_fuzz_smoke fuzz_parser.cpp smoke.cpp)
target_link_libraries(facet_fuzz_smoke PRIVATE facet::generator)
target_compile_definitions(facet_fuzz_smoke PRIVATE FACET_FUZZ_SEED_DIRS="${FACET_FUZZ_SEED_LIST}")
add_test(NAME facet_fuzz_smoke COMMAND facet_fuzz_smoke)
set_tests_properties(facet_fuzz_smoke PROPERTIES TIMEOUT 300)

if(FACET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "FACET_FUZZ needs clang (libFuzzer); fuzz_parser is not built with ${CMAKE_CXX_COMPILER_ID}")
    return()
  endif()
  set(FACET_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

  # An instrumented copy of the generator: the same sources, include folders and definitions.
  get_target_property(gen_sources facet_generator SOURCES)
  get_target_property(gen_dir facet_generator SOURCE_DIR)
  set(fuzz_gen_sources "")
  foreach(src IN LISTS gen_sources)
    if(IS_ABSOLUTE "${src}")
      list(APPEND fuzz_gen_sources "${src}")
    else()
      list(APPEND fuzz_gen_sources "${gen_dir}/${src}")
    endif()
  endforeach()
  add_library(facet_generator_fuzz STATIC ${fuzz_gen_sources})
  # embedded.cpp is generated in generator/: build facet_generator's custom command first.
  add_dependencies(facet_generator_fuzz facet_generator)
  target_include_directories(facet_generator_fuzz PUBLIC ${gen_dir}/include
                             PRIVATE ${gen_dir}/src ${PROJECT_SOURCE_DIR}/templates/cpp)
  target_compile_definitions(facet_generator_fuzz PUBLIC FACET_VERSION="${PROJECT_VERSION}")
  target_compile_options(facet_generator_fuzz PRIVATE -fsanitize=fuzzer-no-link ${FACET_FUZZ_FLAGS})

  add_executable(fuzz_parser fuzz_parser.cpp)
  target_link_libraries(fuzz_parser PRIVATE facet_generator_fuzz)
  target_compile_options(fuzz_parser PRIVATE -fsanitize=fuzzer ${FACET_FUZZ_FLAGS})
  target_link_options(fuzz_parser PRIVATE -fsanitize=fuzzer ${FACET_FUZZ_FLAGS})
  set_target_properties(fuzz_parser PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
