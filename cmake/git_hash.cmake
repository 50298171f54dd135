# Writes include/snapoff/version.h at every build (cmake -P, from the
# snapoff_version target in CMakeLists.txt), so that the commit a binary
# reports in its summaries, CSV headers and snapshots is the one it was built
# from, not the one CMake was configured at. "-dirty": tracked files differed
# from that commit when the binary was built. configure_file rewrites the
# header only when its text changes, so an unchanged commit recompiles nothing.
# In: SRC (source dir), IN (version.h.in), OUT, GIT (git executable or empty),
# PROJECT_VERSION.
set(SNAPOFF_GIT_HASH "unknown")
if(GIT AND EXISTS "${SRC}/.git")
  execute_process(COMMAND "${GIT}" rev-parse --short=12 HEAD WORKING_DIRECTORY "${SRC}" OUTPUT_VARIABLE _h
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _r)
  if(_r EQUAL 0 AND _h)
    set(SNAPOFF_GIT_HASH "${_h}")
    execute_process(COMMAND "${GIT}" status --porcelain --untracked-files=no WORKING_DIRECTORY "${SRC}" OUTPUT_VARIABLE _s
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _r)
    if(NOT _r EQUAL 0 OR _s)
      set(SNAPOFF_GIT_HASH "${_h}-dirty")
    endif()
  endif()
endif()
configure_file("${IN}" "${OUT}" @ONLY)
