# The device bus (docs/devices.md): the slave protocol over DDS. The only library that links
# Cyclone DDS; its headers name nothing of it, so the runtime and the interpreter see plain C++.
idlc_generate(TARGET slp_msgs FILES slp_msgs.idl WARNINGS no-implicit-extensibility)
idlc_generate(TARGET slp_devices FILES slp_devices.idl WARNINGS no-implicit-extensibility)  # device_list.hpp

file(GLOB slp_bus_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(slp_bus STATIC ${slp_bus_sources})
target_include_directories(slp_bus PUBLIC ${PROJECT_SOURCE_DIR})
# Cyclone DDS is loaded at the bus's first call (bus/dds_library.cpp), not linked: a command that never
# uses the bus does not pay for loading it (docs/performance.md, "Start-up without the bus").
target_link_libraries(slp_bus PUBLIC slp_runtime PRIVATE slp_msgs slp_devices fmt::fmt ${CMAKE_DL_LIBS})
target_include_directories(slp_bus SYSTEM PRIVATE
  $<TARGET_PROPERTY:CycloneDDS::ddsc,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(slp_bus PRIVATE SLP_DDS_LIBRARY="$<TARGET_SONAME_FILE_NAME:CycloneDDS::ddsc>"
  $<TARGET_PROPERTY:CycloneDDS::ddsc,INTERFACE_COMPILE_DEFINITIONS>)

# DDS Security's plug-ins (docs/devices.md, "A secured cell"): Debian ships them in a folder of
# their own beside libddsc, which Cyclone is given by full path.
find_path(slp_dds_security_dir libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} PATH_SUFFIXES libddsc0debian NO_DEFAULT_PATH)
if(NOT slp_dds_security_dir)
  set(slp_dds_security_dir /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian)
endif()
target_compile_definitions(slp_bus PRIVATE SLP_DDS_SECURITY_DIR="${slp_dds_security_dir}")
