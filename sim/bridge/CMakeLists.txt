# The simulator's DDS edge: command validation and the per-robot links.
add_library(qs_sim_bridge STATIC command_validator.cpp sim_bridge.cpp)
target_link_libraries(qs_sim_bridge PUBLIC qs_sim_core qs_dds qs_model)
target_compile_options(qs_sim_bridge PRIVATE ${QS_WARNINGS})

qs_add_test(sim_bridge_test SOURCES test/command_validator_test.cpp LIBS qs_sim_bridge)
