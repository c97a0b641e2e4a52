# All topic types, compiled by idlc into one static library (XTypes type information kept).
idlc_generate(TARGET qs_idl_gen
  FILES common.idl sensors.idl commands.idl perception.idl game.idl
  DEFAULT_EXTENSIBILITY final)
# The generated C travels as INTERFACE sources: compile it here once (taken as qs_idl's own
# sources, so that the installed qs_idl needs nothing of the build tree).
get_target_property(QS_IDL_SOURCES qs_idl_gen INTERFACE_SOURCES)
add_library(qs_idl STATIC ${QS_IDL_SOURCES})
add_dependencies(qs_idl qs_idl_gen_generate)
target_link_libraries(qs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(qs_idl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${QS_INSTALL_INCLUDE}/idl>)
set_target_properties(qs_idl PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
# The IDL text is embedded in every recording so old logs stay decodable.
file(READ common.idl QS_IDL_COMMON)
file(READ sensors.idl QS_IDL_SENSORS)
file(READ commands.idl QS_IDL_COMMANDS)
file(READ perception.idl QS_IDL_PERCEPTION)
file(READ game.idl QS_IDL_GAME)
configure_file(idl_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/qs_idl_text.hpp @ONLY)

# installed (component dev): the IDL, the generated C types and the IDL text header
qs_install_dev(TARGETS qs_idl)
install(FILES common.idl sensors.idl commands.idl perception.idl game.idl
  DESTINATION ${CMAKE_INSTALL_DATADIR}/quadsoccer/idl COMPONENT dev)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ DESTINATION ${QS_INSTALL_INCLUDE}/idl COMPONENT dev
  FILES_MATCHING PATTERN "*.h" PATTERN "qs_idl_text.hpp" PATTERN CMakeFiles EXCLUDE)
