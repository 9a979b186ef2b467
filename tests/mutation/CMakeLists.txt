# The mutation catalogue's check (cheap, in CI): every mutant's original text occurs exactly
# once in its file, so that every mutant applies. The full mutation run (tests/mutation/run.sh)
# is not part of the suite; see docs/MUTATION.md. The planted catalogues show that the check
# fails when it should.
set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
add_test(NAME Mutation.CatalogueIsValid COMMAND bash ${run} --list)
add_test(NAME Mutation.PlantedDuplicateTextIsCaught
         COMMAND bash ${run} --list --catalogue ${CMAKE_CURRENT_SOURCE_DIR}/planted/twice.txt)
add_test(NAME Mutation.PlantedMissingTextIsCaught
         COMMAND bash ${run} --list --catalogue ${CMAKE_CURRENT_SOURCE_DIR}/planted/missing.txt)
# Those two must exit non-zero, naming the mutant and the count (with a pass expression CTest
# ignores the exit code; the message is printed only on the error path, which exits 1).
set_tests_properties(Mutation.PlantedDuplicateTextIsCaught PROPERTIES PASS_REGULAR_EXPRESSION
  "catalogue error: planted-twice: edit 1: the original text occurs ([2-9]|[1-9][0-9]+) times")
set_tests_properties(Mutation.PlantedMissingTextIsCaught PROPERTIES PASS_REGULAR_EXPRESSION
  "catalogue error: planted-missing: edit 1: the original text occurs 0 times")
