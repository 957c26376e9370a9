# Runs state_roundtrip save, then load in a second process, and compares the two traces.
# -DPROGRAM=<state_roundtrip> -DLEARNER=<name> -DDIR=<scratch directory>
file(MAKE_DIRECTORY "${DIR}")
execute_process(COMMAND "${PROGRAM}" save "${LEARNER}" "${DIR}/${LEARNER}.state" "${DIR}/${LEARNER}.saved"
                RESULT_VARIABLE saved)
if(NOT saved EQUAL 0)
  message(FATAL_ERROR "state_roundtrip save ${LEARNER} failed: ${saved}")
endif()
execute_process(COMMAND "${PROGRAM}" load "${LEARNER}" "${DIR}/${LEARNER}.state" "${DIR}/${LEARNER}.loaded"
                RESULT_VARIABLE loaded)
if(NOT loaded EQUAL 0)
  message(FATAL_ERROR "state_roundtrip load ${LEARNER} failed: ${loaded}")
endif()
file(READ "${DIR}/${LEARNER}.saved" a)
file(READ "${DIR}/${LEARNER}.loaded" b)
if(a STREQUAL "")
  message(FATAL_ERROR "the trace of ${LEARNER} is empty")
endif()
if(NOT a STREQUAL b)
  message(FATAL_ERROR "the learner ${LEARNER} loaded in a fresh process did not continue bit-identically")
endif()
