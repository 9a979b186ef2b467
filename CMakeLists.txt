cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(FACET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACET_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# The vector ISA of the CPU backend's compiled models (the built-in standard library here; a
# user's file at run time follows $FACET_CPU_ARCH or --cpu-arch): `native` is the host's
# (-march=native), `portable` the compiler's default target (x86-64 baseline).
set(FACET_CPU_ARCH native CACHE STRING "CPU backend vector ISA: native or portable")
set_property(CACHE FACET_CPU_ARCH PROPERTY STRINGS native portable)
if(FACET_CPU_ARCH STREQUAL "native")
  set(FACET_CPU_ARCH_FLAGS -march=native)
elseif(FACET_CPU_ARCH STREQUAL "portable")
  set(FACET_CPU_ARCH_FLAGS "")
else()
  message(FATAL_ERROR "FACET_CPU_ARCH must be native or portable, not '${FACET_CPU_ARCH}'")
endif()

# Warnings are errors everywhere in the project's own code.
add_compile_options(-Wall -Wextra -Werror)
# The CPU float variant must round like lavapipe: no FMA contraction, errno-free math so that
# loops with sqrt vectorize. These flags are part of the agreement contract (see README).
add_compile_options(-ffp-contract=off -fno-math-errno)
if(FACET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # g++ 12 under ASan warns "may be used uninitialized" inside <regex>'s own std::function
  # moves (tests/generator/emit_compile_test.cpp); a false positive that -Werror makes fatal.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(glslang CONFIG REQUIRED)
find_package(SPIRV-Tools CONFIG REQUIRED)
find_package(SPIRV-Tools-opt CONFIG REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm CONFIG QUIET)
find_package(GTest REQUIRED)
find_package(benchmark CONFIG QUIET)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# GNU MPFR (Debian libmpfr-dev, with GMP): the multiple precision of the exact reference
# (runtime/src/judge/exact.cpp, docs/ACCURACY.md).
find_path(MPFR_INCLUDE_DIR mpfr.h REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
add_library(facet_mpfr INTERFACE)
target_include_directories(facet_mpfr SYSTEM INTERFACE ${MPFR_INCLUDE_DIR})
target_link_libraries(facet_mpfr INTERFACE ${MPFR_LIBRARY} ${GMP_LIBRARY})
find_program(FACET_GLSLANG_VALIDATOR glslangValidator REQUIRED)

add_subdirectory(generator)
add_subdirectory(runtime)
add_subdirectory(lab)
add_subdirectory(cli)

# The CMake package (docs/BUILD.md): `cmake --install` puts the facet binary, the standard
# library's source, the C++ prelude and facetConfig.cmake under the prefix.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(FACET_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/facet)
set(FACET_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/facet)
install(TARGETS facet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY templates/terms/ DESTINATION ${FACET_INSTALL_DATADIR}/terms
        FILES_MATCHING PATTERN "*.facet")
install(FILES templates/cpp/facet_prelude.h templates/cpp/facet_abi.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/facet)
configure_package_config_file(cmake/facetConfig.cmake.in
  ${PROJECT_BINARY_DIR}/facetConfig.cmake INSTALL_DESTINATION ${FACET_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_INCLUDEDIR FACET_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/facetConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/facetConfig.cmake ${PROJECT_BINARY_DIR}/facetConfigVersion.cmake
        cmake/facetShaders.cmake DESTINATION ${FACET_INSTALL_CMAKEDIR})

enable_testing()
add_subdirectory(bench)
add_subdirectory(tests)
