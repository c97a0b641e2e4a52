# The locomotion module on one robot in the ODE world: trials (library), the
# quadsoccer-gait-test tool and the ODE walking tests.
add_library(qs_gait_trial STATIC gait_trial.cpp)
target_link_libraries(qs_gait_trial PUBLIC qs_physics qs_locomotion qs_model)
target_compile_options(qs_gait_trial PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-gait-test gait_test_tool.cpp)
target_link_libraries(quadsoccer-gait-test PRIVATE qs_gait_trial CLI11::CLI11)
target_compile_options(quadsoccer-gait-test PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-gait-test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

qs_add_test(walking_test SOURCES walking_test.cpp LIBS qs_gait_trial qs_testing TIMEOUT 180)
