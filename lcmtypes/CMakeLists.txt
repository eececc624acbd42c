# Message types, generated at build time by lcm-gen for C++, Python and Java.
file(GLOB KFLOC_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)

lcm_wrap_types(
  CPP_HEADERS kfloc_cpp_headers
  PYTHON_SOURCES kfloc_python_sources
  JAVA_SOURCES kfloc_java_sources
  DESTINATION ${PROJECT_BINARY_DIR}/lcmtypes
  ${KFLOC_LCM_FILES})

lcm_add_library(kfloc_lcmtypes CPP ${kfloc_cpp_headers})
add_library(kfloc::lcmtypes ALIAS kfloc_lcmtypes)
target_include_directories(kfloc_lcmtypes INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/lcmtypes>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kfloc_lcmtypes INTERFACE lcm)
# lcm_coretypes.h (LCM 1.5.3) decodes doubles through an int64_t* cast of a double*, which
# breaks strict aliasing: GCC 12 at -O2 then decodes every double as 0. Every translation
# unit that includes the generated types is compiled without that assumption (exported, so
# find_package(kfloc) consumers get it too). tests/common checks the decoded values.
target_compile_options(kfloc_lcmtypes INTERFACE -fno-strict-aliasing)
set_target_properties(kfloc_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)

# Python: build/lcmtypes/kfloc is the package; scripts put build/lcmtypes on sys.path.
add_custom_target(kfloc_lcmtypes_python ALL DEPENDS ${kfloc_python_sources})

# Java: the jar that lcm-spy needs to decode every channel by name.
if(Java_FOUND)
  include(UseJava)
  get_target_property(LCM_JAR lcm-java JAR_FILE)
  add_jar(kfloc_lcmtypes_jar ${kfloc_java_sources}
    INCLUDE_JARS ${LCM_JAR}
    OUTPUT_NAME kfloc-types
    OUTPUT_DIR ${PROJECT_BINARY_DIR}/java)
  install_jar(kfloc_lcmtypes_jar DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
else()
  message(WARNING "No Java compiler found: the lcm-spy types jar is not built")
endif()

install(TARGETS kfloc_lcmtypes EXPORT kflocLcmtypesTargets)
lcm_install_headers(${kfloc_cpp_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  RELATIVE_PATH ${PROJECT_BINARY_DIR}/lcmtypes)
