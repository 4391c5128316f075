# Writes OUT (a header defining HEFT_GIT_REVISION) from `git describe` of SOURCE_DIR, touching the
# file only when the revision changed, so that every build reports the commit it was built from
# without recompiling when nothing changed.
execute_process(COMMAND git describe --always --dirty --abbrev=10 WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT revision)
  set(revision "unknown")  # a source tarball: no git
endif()
set(content "#pragma once\n#define HEFT_GIT_REVISION \"${revision}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUT}" "${content}")
endif()
