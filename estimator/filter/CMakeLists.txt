# Filter core and models: header-only, Eigen only (no LCM, no I/O).
add_library(kfloc_filter INTERFACE)
add_library(kfloc::filter ALIAS kfloc_filter)
target_include_directories(kfloc_filter INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kfloc_filter INTERFACE Eigen3::Eigen Boost::headers)
set_target_properties(kfloc_filter PROPERTIES EXPORT_NAME filter)
install(TARGETS kfloc_filter EXPORT kflocFilterTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
