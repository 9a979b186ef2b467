# tests/package: the consumer project against the installed package (cmake -P script).
# Fails (FATAL_ERROR) on the first step that does not do what docs/BUILD.md says.
cmake_minimum_required(VERSION 3.21)
file(REMOVE_RECURSE "${SCRATCH}")
set(prefix "${SCRATCH}/prefix")
set(src "${SCRATCH}/src")
set(bin "${SCRATCH}/build")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${FACET_BUILD_DIR}" --prefix "${prefix}")
foreach(f bin/facet lib/cmake/facet/facetConfig.cmake lib/cmake/facet/facetConfigVersion.cmake
          lib/cmake/facet/facetShaders.cmake include/facet/facet_prelude.h
          share/facet/terms/models.facet)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()

file(COPY "${FACET_SOURCE_DIR}/examples/consumer/" DESTINATION "${src}")
run("configure" ${CMAKE_COMMAND} -S "${src}" -B "${bin}" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}")
run("first build" ${CMAKE_COMMAND} --build "${bin}")
run("the consumer" "${bin}/app")
if(NOT last_output MATCHES "red_paint at 30/30 degrees")
  message(FATAL_ERROR "the consumer printed:\n${last_output}")
endif()
set(header "${bin}/facet/paint/cpp/paint.h")
file(READ "${header}" before)

# An edit of the imported file's formula: the step reruns (the depfile names coat.facet) and
# the header has the new constant.
file(READ "${src}/coat.facet" coat)
string(REPLACE "pow(1 - clamp(LoH, 0, 1), 5)" "pow(1 - clamp(LoH, 0, 1), 5) * 0.375" coat "${coat}")
file(WRITE "${src}/coat.facet" "${coat}")
run("rebuild after editing the import" ${CMAKE_COMMAND} --build "${bin}")
file(READ "${header}" after)
if(after STREQUAL before OR NOT after MATCHES "0\\.375f")
  message(FATAL_ERROR "editing the imported coat.facet did not regenerate ${header}")
endif()
run("the consumer after the edit" "${bin}/app")

# A comment in the import: facet reruns, the header's content is the same, so nothing that
# includes it is recompiled (no rebuild cascade).
file(APPEND "${src}/coat.facet" "// a comment changes no output\n")
run("rebuild after a comment" ${CMAKE_COMMAND} --build "${bin}")
if(NOT last_output MATCHES "facet: emitting")
  message(FATAL_ERROR "a change to the import did not rerun facet:\n${last_output}")
endif()
if(last_output MATCHES "main\\.cpp")
  message(FATAL_ERROR "an unchanged header recompiled main.cpp:\n${last_output}")
endif()

# The consumer's own consistency test (facet_add_consistency_test).
run("the consumer's tests" ${CMAKE_CTEST_COMMAND} --test-dir "${bin}" --output-on-failure)
message(STATUS "package test: install, build, rebuild on an imported edit, no cascade: ok")
