# quadsoccer-config-doc: docs/config.md from the configuration schemas.
add_library(qs_config_page STATIC config_page.cpp)
target_link_libraries(qs_config_page PUBLIC qs_config qs_model qs_vision qs_strategy)
target_compile_options(qs_config_page PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-config-doc main.cpp)
target_link_libraries(quadsoccer-config-doc PRIVATE qs_config_page)
target_compile_options(quadsoccer-config-doc PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-config-doc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

qs_add_test(config_page_test SOURCES test/config_page_test.cpp LIBS qs_config_page qs_testing)
