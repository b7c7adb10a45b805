# The language server (`slp lsp`, docs/editors.md): LSP 3.17 over a pair of streams, on the
# language (slp_language). Links no CLI11 and no line editing (tests/check_layering.cmake).
file(GLOB slp_lsp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slp_lsp STATIC ${slp_lsp_sources})
target_include_directories(slp_lsp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slp_lsp PUBLIC slp_language slp_names slp_grammar slp_runtime nlohmann_json::nlohmann_json
                      fmt::fmt)
