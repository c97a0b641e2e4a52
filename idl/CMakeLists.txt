# All topic types, compiled by idlc into one static library (XTypes type information kept).
idlc_generate(TARGET qs_idl_gen
  FILES common.idl sensors.idl commands.idl perception.idl game.idl
  DEFAULT_EXTENSIBILITY final)
# The generated C travels as INTERFACE sources: compile it here once, privately.
add_library(qs_idl STATIC)
target_link_libraries(qs_idl PRIVATE qs_idl_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(qs_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(qs_idl PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
# The IDL text is embedded in every recording so old logs stay decodable.
file(READ common.idl QS_IDL_COMMON)
file(READ sensors.idl QS_IDL_SENSORS)
file(READ commands.idl QS_IDL_COMMANDS)
file(READ perception.idl QS_IDL_PERCEPTION)
file(READ game.idl QS_IDL_GAME)
configure_file(idl_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/qs_idl_text.hpp @ONLY)
