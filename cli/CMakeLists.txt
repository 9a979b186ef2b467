# The facet command line: parses arguments and calls the libraries below it (generator, runtime,
# lab); it does no library work of its own.
add_executable(facet main.cpp run_commands.cpp export_command.cpp)
target_link_libraries(facet PRIVATE facet::generator facet::check facet::bench facet::lab
                      facet::scene facet::stdlib_spirv)
set_target_properties(facet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(FACET_SANITIZE)
  # The tests run this binary under LeakSanitizer: lavapipe and the validation layer stay loaded
  # (tests/support/pin_vulkan_libraries.cpp) so that their own leaks are named and suppressed
  # by tests/runtime/lsan.supp. Sanitizer builds only; a release binary is unchanged.
  target_sources(facet PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/pin_vulkan_libraries.cpp)
endif()
