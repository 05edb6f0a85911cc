# Seeds a corpus, then runs one libFuzzer target for a bounded number of inputs.
#   -DFUZZ_BIN=DIR -DWORK=DIR -DFUZZER=fuzz_decode|fuzz_config -DRUNS=N -DMAX_LEN=BYTES
#   [-DSEED_DIRS=DIR|DIR...]   their *.yaml files are copied into the corpus
# fuzz_decode's corpus comes from make_seeds (valid envelopes).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus)
if(FUZZER STREQUAL "fuzz_decode")
  execute_process(COMMAND ${FUZZ_BIN}/make_seeds ${WORK}/corpus RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_seeds failed: ${rc}")
  endif()
endif()
string(REPLACE "|" ";" SEED_DIRS "${SEED_DIRS}")
foreach(dir IN LISTS SEED_DIRS)
  file(GLOB seeds ${dir}/*.yaml)
  file(COPY ${seeds} DESTINATION ${WORK}/corpus)
endforeach()
string(TIMESTAMP t0 "%s")
execute_process(
  COMMAND ${FUZZ_BIN}/${FUZZER} -runs=${RUNS} -max_len=${MAX_LEN} -seed=1 -print_final_stats=1
          -artifact_prefix=${WORK}/ ${WORK}/corpus
  RESULT_VARIABLE rc)
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
message(STATUS "${FUZZER}: ${RUNS} inputs in about ${seconds} s")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} found a failure (exit ${rc}); the input is in ${WORK}/")
endif()
