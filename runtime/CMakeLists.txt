# The cell: model, servo engine, devices, simulation. Knows nothing of the language; its names fold
# case by the one rule of names/ (the library below every other).
file(GLOB slp_runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slp_runtime STATIC ${slp_runtime_sources})
target_include_directories(slp_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slp_runtime PUBLIC slp_names Eigen3::Eigen fmt::fmt)
