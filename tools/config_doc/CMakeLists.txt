# quadsoccer-config-doc: docs/config.md from the configuration schemas.
add_executable(quadsoccer-config-doc main.cpp)
target_link_libraries(quadsoccer-config-doc PRIVATE qs_config)
target_compile_options(quadsoccer-config-doc PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-config-doc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
