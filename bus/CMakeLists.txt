# The device bus (docs/devices.md): the slave protocol over DDS. The only library that links
# Cyclone DDS; its headers name nothing of it, so the runtime and the interpreter see plain C++.
idlc_generate(TARGET slp_msgs FILES slp_msgs.idl WARNINGS no-implicit-extensibility)
idlc_generate(TARGET slp_devices FILES slp_devices.idl WARNINGS no-implicit-extensibility)  # device_list.hpp

file(GLOB slp_bus_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slp_bus STATIC ${slp_bus_sources})
target_include_directories(slp_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(slp_bus PUBLIC slp_runtime PRIVATE slp_msgs slp_devices CycloneDDS::ddsc fmt::fmt)
