# Writes OUT (a header defining TC_VERSION) from `git describe`, only when it changed, so a
# build after a commit reports the commit without recompiling anything else.
execute_process(COMMAND git describe --tags --always --dirty WORKING_DIRECTORY "${SRC}"
                OUTPUT_VARIABLE v OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR v STREQUAL "")
  set(v "unknown")
endif()
set(text "#pragma once\n#define TC_VERSION \"${BASE}-${v}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
