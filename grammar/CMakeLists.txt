# The language and the definition-file formats. PEGTL is linked here and nowhere else.
file(GLOB slp_grammar_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slp_grammar STATIC ${slp_grammar_sources})
target_include_directories(slp_grammar PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slp_grammar PRIVATE taocpp::pegtl PUBLIC slp_names fmt::fmt)
