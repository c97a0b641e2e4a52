# quadsoccer-gait-test: the locomotion module on one robot in the ODE world.
add_executable(quadsoccer-gait-test gait_test_tool.cpp)
target_link_libraries(quadsoccer-gait-test PRIVATE qs_physics qs_locomotion qs_model CLI11::CLI11)
target_compile_options(quadsoccer-gait-test PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-gait-test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
