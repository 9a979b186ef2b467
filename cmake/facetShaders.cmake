# facet_add_shaders() and facet_add_consistency_test(): facet at build time, in a user's CMake
# project (docs/BUILD.md). Included by facetConfig.cmake; needs the imported executable
# facet::facet and the INTERFACE target facet::runtime.
#
# The depfiles facet writes hold absolute paths: CMP0116 (CMake 3.20) makes Ninja read them as
# such. Functions keep the policies in effect where they are defined, so this file sets it.
cmake_policy(PUSH)
cmake_policy(VERSION 3.21)

# facet_add_shaders(<target> FILES a.facet... [TARGETS glsl spirv cpp cpp-double]
#                   [TARGET_ENV vulkan1.0|vulkan1.1|vulkan1.2|vulkan1.3] [VN prefix]
#                   [OUTPUT_DIR dir])
#
# One build step per file: `facet emit FILE --target ... -o OUTPUT_DIR/<stem> --depfile ...`.
# The step reruns when the file, anything it imports (the depfile) or facet changes; outputs
# whose content is unchanged keep their time stamps, so nothing downstream rebuilds. The outputs
# are known at configure time (`facet emit --print-outputs`; the configuration reruns when a
# listed file changes, in case it declares a new model). <target> gets the outputs as sources
# (none of them compiled), OUTPUT_DIR/<stem>/{cpp,cpp-double,spirv} as include folders and
# facet::runtime (the flags the agreement needs). TARGET_ENV and VN pass --target-env and --vn
# (the SPIR-V's Vulkan version, the prefix of its arrays' names).
function(facet_add_shaders target)
  cmake_parse_arguments(PARSE_ARGV 1 FAS "" "OUTPUT_DIR;TARGET_ENV;VN" "FILES;TARGETS")
  if(FAS_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "facet_add_shaders: unknown arguments: ${FAS_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT FAS_FILES)
    message(FATAL_ERROR "facet_add_shaders(${target}): FILES is empty")
  endif()
  if(NOT FAS_TARGETS)
    set(FAS_TARGETS cpp spirv)
  endif()
  if(NOT FAS_OUTPUT_DIR)
    set(FAS_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/facet)
  endif()
  list(JOIN FAS_TARGETS "," target_list)
  set(spirv_args)
  if(FAS_TARGET_ENV)
    list(APPEND spirv_args --target-env "${FAS_TARGET_ENV}")
  endif()
  if(FAS_VN)
    list(APPEND spirv_args --vn "${FAS_VN}")
  endif()
  get_target_property(facet_exe facet::facet IMPORTED_LOCATION)
  if(NOT facet_exe)
    set(facet_exe $<TARGET_FILE:facet::facet>)
  endif()
  foreach(file IN LISTS FAS_FILES)
    get_filename_component(abs "${file}" ABSOLUTE)
    get_filename_component(stem "${file}" NAME_WE)
    set(dir "${FAS_OUTPUT_DIR}/${stem}")
    execute_process(
      COMMAND "${facet_exe}" emit "${abs}" --target "${target_list}" -o "${dir}" ${spirv_args}
              --print-outputs
      OUTPUT_VARIABLE outputs ERROR_VARIABLE error RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "facet_add_shaders(${target}): ${file}:\n${error}")
    endif()
    string(REGEX REPLACE "\n$" "" outputs "${outputs}")
    string(REPLACE "\n" ";" outputs "${outputs}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${abs}")
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND facet::facet emit "${abs}" --target "${target_list}" -o "${dir}" ${spirv_args}
              --depfile "${dir}.d"
      MAIN_DEPENDENCY "${abs}"
      DEPENDS facet::facet
      DEPFILE "${dir}.d"
      COMMENT "facet: emitting ${file} (${target_list})"
      VERBATIM)
    set_source_files_properties(${outputs} PROPERTIES HEADER_FILE_ONLY ON GENERATED ON)
    target_sources(${target} PRIVATE ${outputs})
    target_include_directories(${target} PRIVATE "${dir}/cpp" "${dir}/cpp-double" "${dir}/spirv")
  endforeach()
  target_link_libraries(${target} PRIVATE facet::runtime)
endfunction()

# facet_add_consistency_test(NAME FILES a.facet... [COUNT n])
#
# One CTest test per file, NAME (one file) or NAME.<stem>: `facet check FILE --count n` runs
# every backend (lavapipe and the CPU) and fails when they disagree beyond the derived bounds.
function(facet_add_consistency_test name)
  cmake_parse_arguments(PARSE_ARGV 1 FCT "" "COUNT" "FILES")
  if(FCT_UNPARSED_ARGUMENTS OR NOT FCT_FILES)
    message(FATAL_ERROR "facet_add_consistency_test(${name} FILES a.facet... [COUNT n])")
  endif()
  set(count_args)
  if(FCT_COUNT)
    set(count_args --count ${FCT_COUNT})
  endif()
  list(LENGTH FCT_FILES n)
  foreach(file IN LISTS FCT_FILES)
    get_filename_component(abs "${file}" ABSOLUTE)
    get_filename_component(stem "${file}" NAME_WE)
    set(test_name ${name})
    if(n GREATER 1)
      set(test_name ${name}.${stem})
    endif()
    add_test(NAME ${test_name} COMMAND facet::facet check "${abs}" ${count_args})
  endforeach()
endfunction()

cmake_policy(POP)
