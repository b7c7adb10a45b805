# Fails when a Catch2 test name has a character that catch_discover_tests cannot carry (`;` splits
# the list CTest gets, `[` starts a tag, a leading `-` reads as an option), so the tests after it
# would silently never run, or fail for no reason of their own.
file(GLOB_RECURSE files ${SOURCE_DIR}/tests/*.cpp)
set(failures "")
foreach(f ${files})
  # The name may stand on the line after `TEST_CASE(` (clang-format wraps a long one there).
  file(READ ${f} content)
  string(REGEX MATCH "TEST_CASE\\([ \t\r\n]*\"([^\"]*[;[]|-)[^\"]*\"" hit "${content}")
  if(hit)
    string(REPLACE ";" "<semicolon>" hit "${hit}")
    list(APPEND failures "${f}: ${hit}")
  endif()
endforeach()
if(failures)
  string(REPLACE ";" "\n" text "${failures}")
  message(FATAL_ERROR "test names with `;` or `[` or a leading `-`:\n${text}")
endif()
