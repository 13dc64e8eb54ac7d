# Runs softgrains on a bad input and checks that it fails cleanly: exit code non-zero (and not
# a crash: 1 is the input-error code), and the message matches REGEX (file and parameter named).
# SET, if given, is passed as one --set override.
if(DEFINED SET)
  execute_process(COMMAND ${EXE} ${PRM} --set "${SET}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
else()
  execute_process(COMMAND ${EXE} ${PRM} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
message(STATUS "exit code ${rc}; stderr: ${err}")
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "expected exit code 1 (input error), got '${rc}'")
endif()
if(NOT "${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "message does not match '${REGEX}'")
endif()
