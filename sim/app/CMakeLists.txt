# The referee-simulator process.
add_library(qs_sim_app STATIC simulation.cpp)
target_link_libraries(qs_sim_app PUBLIC qs_sim_core qs_sim_bridge qs_dds qs_config)
target_compile_options(qs_sim_app PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-sim main.cpp)
target_link_libraries(quadsoccer-sim PRIVATE qs_sim_app CLI11::CLI11)
target_compile_options(quadsoccer-sim PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

