# Docs.TermReferenceIsCurrent: docs/terms.md is what `facet list --markdown` prints today.
execute_process(COMMAND "${FACET}" list --markdown OUTPUT_VARIABLE now RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "facet list --markdown failed (${rc})")
endif()
file(READ "${DOC}" committed)
if(NOT now STREQUAL committed)
  message(FATAL_ERROR "${DOC} is stale: the library's doc comments changed. Run "
                      "scripts/update-docs.sh (it prints the diff) and commit the result.")
endif()
