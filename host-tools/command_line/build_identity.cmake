# The build's identity: RTHS_VERSION (the project version) and RTHS_COMMIT (the git commit,
# 12 hex digits, "-dirty" when the tree had uncommitted changes at configure time, "unknown"
# outside a git checkout). Both builds (host and target) include this file, so the host tools
# and the target image name the same commit. The configuration re-runs when HEAD moves (a
# commit, checkout or rebase), so the commit never goes stale between configures.
set(RTHS_VERSION ${PROJECT_VERSION})
set(RTHS_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE rths_head OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rths_git_status ERROR_QUIET)
  if(rths_git_status EQUAL 0)
    set(RTHS_COMMIT ${rths_head})
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} update-index -q --refresh
                    OUTPUT_QUIET ERROR_QUIET)
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} diff-index --quiet HEAD --
                    RESULT_VARIABLE rths_dirty ERROR_QUIET)
    if(NOT rths_dirty EQUAL 0)
      string(APPEND RTHS_COMMIT "-dirty")
    endif()
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --absolute-git-dir
                    OUTPUT_VARIABLE rths_git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(EXISTS ${rths_git_dir}/logs/HEAD)
      set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${rths_git_dir}/logs/HEAD)
    endif()
  endif()
endif()
message(STATUS "rths ${RTHS_VERSION}, commit ${RTHS_COMMIT}")
