# swarmsweep_forbid_includes(TARGET <lib> PATTERN <regex> REASON <text>)
# Fails the build of <lib> when any of its sources or headers includes a header matching <regex>.
# Linking alone cannot enforce this: Debian installs every header under /usr/include.
function(swarmsweep_forbid_includes)
  cmake_parse_arguments(ARG "" "TARGET;PATTERN;REASON" "DIRS" ${ARGN})
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${ARG_TARGET}_includes.ok)
  set(files)
  foreach(dir ${ARG_DIRS})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${dir}/*.hpp ${dir}/*.cpp ${dir}/*.h)
    list(APPEND files ${found})
  endforeach()
  set(list_file ${CMAKE_CURRENT_BINARY_DIR}/${ARG_TARGET}_sources.txt)
  string(REPLACE ";" "\n" file_lines "${files}")
  file(WRITE ${list_file} "${file_lines}\n")
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} "-DPATTERN=${ARG_PATTERN}" "-DREASON=${ARG_REASON}" -DSTAMP=${stamp}
            -DLIST_FILE=${list_file} -P ${PROJECT_SOURCE_DIR}/cmake/CheckIncludes.cmake
    DEPENDS ${files} ${PROJECT_SOURCE_DIR}/cmake/CheckIncludes.cmake
    COMMENT "Checking that ${ARG_TARGET} includes no forbidden headers"
    VERBATIM)
  add_custom_target(${ARG_TARGET}_include_check DEPENDS ${stamp})
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_include_check)
endfunction()
