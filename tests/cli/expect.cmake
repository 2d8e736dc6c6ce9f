# Runs one command and checks its exit code and output, for the CLI tests:
#   cmake -DCOMMAND=<;-list> -DEXIT=<code> -DMATCH=<regex> [-DSTREAM=stdout|stderr] [-DTIMEOUT=seconds] -P expect.cmake
# A command that must fail must also say why, in one line on stderr.
unset(ENV{CI})  # the tests' own scratch goldens; CI=true's refusal has its own test
unset(ENV{KAITEN_UPDATE_GOLDENS})
if(NOT TIMEOUT)
  set(TIMEOUT 60)  # seconds; a long check says how long it may take
endif()
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT ${TIMEOUT})
if(NOT STREAM)
  set(STREAM stdout)
endif()
if(STREAM STREQUAL "stderr")
  set(text "${err}")
else()
  set(text "${out}")
endif()
if(NOT rc STREQUAL EXIT)
  message(FATAL_ERROR "exit code ${rc}, expected ${EXIT}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT text MATCHES "${MATCH}")
  message(FATAL_ERROR "${STREAM} does not match '${MATCH}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(STREAM STREQUAL "stderr")
  string(STRIP "${err}" stripped)
  if(stripped MATCHES "\n")
    message(FATAL_ERROR "the error takes more than one line:\n${err}")
  endif()
endif()
