# ctest docs.cpp.*: run one documentation snippet (cmake/DocSnippets.cmake) and compare its
# standard output with the page's ```text block, when the page gives one.
#   cmake -DPROGRAM=<exe> [-DEXPECTED=<file>] -P run_snippet.cmake
execute_process(COMMAND ${PROGRAM} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} exited with ${rc}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(EXPECTED)
  file(READ ${EXPECTED} want)
  if(NOT out STREQUAL want)
    message(FATAL_ERROR "${PROGRAM}: the output differs from the page's text block\n--- page:\n${want}--- program:\n${out}")
  endif()
endif()
message(STATUS "snippet ok: ${PROGRAM}")
