# SPDX-License-Identifier: MIT
# Script mode (cmake -P), run at every build: writes OUT (a C++ source with the git revision of
# SOURCE_DIR, whether its tracked files differ from it, and the build flags) only when its content
# changes, so that a new commit or an edit re-stamps the outputs without rebuilding everything.
# A source tree without git (a tarball) is stamped "unknown".
find_package(Git QUIET)
set(revision "unknown")
set(dirty "false")
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc
                  ERROR_QUIET)
  if(NOT rc EQUAL 0)
    set(revision "unknown")
  else()
    execute_process(COMMAND "${GIT_EXECUTABLE}" status --porcelain --untracked-files=no
                    WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE changes ERROR_QUIET)
    if(NOT changes STREQUAL "")
      set(dirty "true")
    endif()
  endif()
endif()
set(content "// Generated at build time by cmake/PhistarRevision.cmake: do not edit.
#include \"provenance.hpp\"
namespace phistar::io {
const Provenance& this_build() {
  static const Provenance p{\"${VERSION}\", \"${revision}\", ${dirty}, R\"(${FLAGS})\"};
  return p;
}
}  // namespace phistar::io
")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUT}" "${content}")
endif()
