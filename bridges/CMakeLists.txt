# Bridges from real sensors' protocols to kfloc's sensor messages, above common/ and beside
# sensors/ and estimator/: protocol parsers (PD6, NMEA attitude, kfloc's CSV lines) and the
# I/O-free bridge node; the device side is apps/bridge_main.cpp.
add_library(kfloc_bridges
  src/fields.cpp
  src/pd6.cpp
  src/nmea_attitude.cpp
  src/csv_lines.cpp
  src/bridge_node.cpp
  src/byte_source.cpp)
add_library(kfloc::bridges ALIAS kfloc_bridges)
target_include_directories(kfloc_bridges PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kfloc_bridges PUBLIC kfloc_common kfloc_lcmtypes PRIVATE kfloc_warnings)
