# Fails when a C++ file of the project is not as clang-format (.clang-format) writes it: the
# project's code is formatted (docs/style.md), and a file left unformatted is told by name.
# One clang-format process checks every file (a process a file took a minute of CI); only when it
# fails are the files checked one by one, to name them.
find_program(CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
set(files "")
foreach(folder names grammar runtime bus language lsp interpreter tests bench fuzz)
  file(GLOB_RECURSE found ${SOURCE_DIR}/${folder}/*.cpp ${SOURCE_DIR}/${folder}/*.hpp)
  list(APPEND files ${found})
endforeach()
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${files}
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
if(status EQUAL 0)
  return()
endif()
set(failures "")
foreach(f ${files})
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${f}
                  WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
  if(NOT status EQUAL 0)
    list(APPEND failures "${f}")
  endif()
endforeach()
if(NOT failures)
  set(failures "(clang-format failed on the files together, on none alone: status ${status})")
endif()
string(REPLACE ";" "\n" text "${failures}")
message(FATAL_ERROR "not clang-formatted (clang-format -i FILE):\n${text}")
