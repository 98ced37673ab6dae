add_subdirectory(unit)
add_subdirectory(gpu)
add_subdirectory(viewer)

# The hostile-file corpus (tests/data/bad, written by its generate.py): every file through the
# CPU-only loader driver under a 2 GiB address-space cap and a per-file timeout, checking the
# exit code and message of each.
add_test(NAME hostile_corpus
         COMMAND ${PROJECT_SOURCE_DIR}/tests/data/bad/run_corpus.sh $<TARGET_FILE:voltex_loadcheck>)
set_tests_properties(hostile_corpus PROPERTIES TIMEOUT 600)
