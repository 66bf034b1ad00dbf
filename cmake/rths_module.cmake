# One CMake target per module, and the include paths it may use.
#
# Every header is included by its path from the repository root ("firmware/core/real.hpp"), but
# no module gets the repository root as include path. A module's folder is linked (a symbolic
# link) into a folder of its own under <build>/modules/<target>/, and that folder is the only
# include path the module gives. A module sees its own headers and those of the modules it links
# (LINKS): an include of anything else is "No such file or directory" at build time.
#
# Header-only modules have no source of their own that would show a wrong include, so on the
# host every header of every module is also compiled alone, against its own module's paths only
# (<target>_headers: one translation unit per header, compiled with the build). A header that
# includes a module its own does not link, or that is not self-contained, fails the build.
# tests/architecture/ proves the rule bites: a deliberately wrong include, compiled with a
# module's own flags, fails; a right one passes.
#
# rths_module(TARGET DIRECTORIES dir... [SOURCES src... | NO_SOURCES] [EXCLUDE regex] [LINKS target...]
#             [FIRMWARE] [NO_HEADER_CHECK])
#   DIRECTORIES  the module's folders, relative to the repository root (usually one)
#   SOURCES      its .cpp files (default: every .cpp in DIRECTORIES); none: an INTERFACE target
#   LINKS        the modules (and libraries) it may include and link: the allowed arrows
#   EXCLUDE      leave out the globbed sources matching this regular expression (the host tools'
#                commands, *_command.cpp, which sit in their library's folder)
#   FIRMWARE     its sources are part of the control image (collected in RTHS_FIRMWARE_SOURCES
#                for the target's image variants, which recompile them with other flags)
#   NO_HEADER_CHECK  no <target>_headers (the host tools' libraries: every header is included by
#                its own .cpp, and Eigen makes a header alone cost seconds)
include_guard(GLOBAL)

function(rths_module target)
  cmake_parse_arguments(PARSE_ARGV 1 MODULE "NO_SOURCES;FIRMWARE;NO_HEADER_CHECK" "EXCLUDE" "DIRECTORIES;SOURCES;LINKS")
  set(root ${CMAKE_BINARY_DIR}/modules/${target})
  set(sources ${MODULE_SOURCES})
  set(headers "")
  foreach(directory ${MODULE_DIRECTORIES})
    if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${directory})
      message(FATAL_ERROR "rths_module(${target}): ${directory} is not a folder of the repository")
    endif()
    set(link ${root}/${directory})
    get_filename_component(parent ${link} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${directory} ${link} SYMBOLIC)
    if(NOT MODULE_SOURCES AND NOT MODULE_NO_SOURCES)
      file(GLOB found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${directory}/*.cpp)
      list(APPEND sources ${found})
    endif()
    file(GLOB found RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${directory}/*.hpp)
    list(APPEND headers ${found})
  endforeach()
  if(MODULE_EXCLUDE AND sources)
    list(FILTER sources EXCLUDE REGEX "${MODULE_EXCLUDE}")
  endif()

  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${root})
    target_link_libraries(${target} PUBLIC ${MODULE_LINKS})
    if(MODULE_FIRMWARE)
      set_property(GLOBAL APPEND PROPERTY RTHS_FIRMWARE_SOURCES ${sources})
    endif()
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${root})
    target_link_libraries(${target} INTERFACE ${MODULE_LINKS})
  endif()
  set_property(GLOBAL APPEND PROPERTY RTHS_MODULES ${target})
  string(REPLACE ";" " " folders "${MODULE_DIRECTORIES}")
  set_property(GLOBAL APPEND_STRING PROPERTY RTHS_MODULE_LIST "${target} ${folders}\n")

  if(NOT RTHS_TARGET_BUILD AND headers AND NOT MODULE_NO_HEADER_CHECK)
    set(checks "")
    foreach(header ${headers})
      string(MAKE_C_IDENTIFIER ${header} name)
      set(check ${CMAKE_BINARY_DIR}/module-checks/${target}/${name}.cpp)
      file(GENERATE OUTPUT ${check} CONTENT "// ${header} alone, with ${target}'s include paths only.\n#include \"${header}\"\n")
      list(APPEND checks ${check})
    endforeach()
    add_library(${target}_headers OBJECT ${checks})
    # Each header in a translation unit of its own, whatever CMAKE_UNITY_BUILD says: merged, a
    # header missing an include would compile on the one before it.
    set_target_properties(${target}_headers PROPERTIES UNITY_BUILD OFF)
    target_link_libraries(${target}_headers PRIVATE ${target})
  endif()
endfunction()

# <build>/modules/modules.txt: every module and its folders, for cmake/module_graph.py (called
# once, at the end of the top-level CMakeLists.txt).
function(rths_write_module_list)
  get_property(list GLOBAL PROPERTY RTHS_MODULE_LIST)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/modules/modules.txt CONTENT "${list}")
endfunction()

