# Names: case folding, the edit distance and did-you-mean, one rule for every library above it
# (grammar, runtime, language, the front ends). Includes nothing of the project, links nothing.
add_library(slp_names STATIC ${CMAKE_CURRENT_SOURCE_DIR}/names.cpp)
target_include_directories(slp_names PUBLIC ${PROJECT_SOURCE_DIR})
