# Seeds a corpus with valid envelopes, then fuzzes the decoder for a bounded number of runs.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus)
execute_process(COMMAND ${FUZZ_BIN}/make_seeds ${WORK}/corpus RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_seeds failed: ${rc}")
endif()
execute_process(
  COMMAND ${FUZZ_BIN}/fuzz_decode -runs=300000 -max_len=4096 -seed=1 -print_final_stats=1
          -artifact_prefix=${WORK}/ ${WORK}/corpus
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzz_decode found a failure (exit ${rc}); the input is in ${WORK}/")
endif()
