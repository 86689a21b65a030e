# A file is a room with one job (docs/style.md, habit 15): no file in src/, include/ or app/ over
# MAX_LINES lines (given as -DMAX_LINES). Names every file over the limit with its count; split
# such a file along the jobs it holds.
file(GLOB_RECURSE files RELATIVE "${SOURCE_DIR}" "${SOURCE_DIR}/src/*" "${SOURCE_DIR}/include/*"
     "${SOURCE_DIR}/app/*")
list(SORT files)
set(problems "")
set(longest "")
set(longest_lines 0)
foreach(file IN LISTS files)
  file(READ "${SOURCE_DIR}/${file}" text)
  # Lines as `wc -l` counts them, plus a last line without its newline.
  string(REGEX REPLACE "[^\n]" "" newlines "${text}")
  string(LENGTH "${newlines}" lines)
  if(NOT text STREQUAL "" AND NOT text MATCHES "\n$")
    math(EXPR lines "${lines} + 1")
  endif()
  if(lines GREATER longest_lines)
    set(longest "${file}")
    set(longest_lines ${lines})
  endif()
  if(lines GREATER MAX_LINES)
    list(APPEND problems "${file}: ${lines} lines (at most ${MAX_LINES})")
  endif()
endforeach()
list(LENGTH files count)
if(problems)
  string(REPLACE ";" "\n  " problems "${problems}")
  message(FATAL_ERROR "  ${problems}")
endif()
message(STATUS "${count} files in src/, include/, app/, each at most ${MAX_LINES} lines; "
               "the longest: ${longest} (${longest_lines})")
