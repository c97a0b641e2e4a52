# tools/vision_eval: the vision's labelled data sets rendered by the simulator's renderer, the
# calibration fit and the accuracy figures. A tool library: the robot's vision (services/
# robot/vision) does not depend on sim/, these tools may.
add_library(qs_vision_eval STATIC dataset.cpp evaluate.cpp fit.cpp pictures.cpp)
target_link_libraries(qs_vision_eval PUBLIC qs_vision qs_render)
target_compile_options(qs_vision_eval PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-calibrate calibrate_cli.cpp)
target_link_libraries(quadsoccer-calibrate PRIVATE qs_vision_eval CLI11::CLI11)
target_compile_options(quadsoccer-calibrate PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-calibrate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# accuracy against ground truth: a program that prints figures, not a test
add_executable(vision_accuracy vision_accuracy.cpp)
target_link_libraries(vision_accuracy PRIVATE qs_vision_eval CLI11::CLI11)
target_compile_options(vision_accuracy PRIVATE ${QS_WARNINGS})
target_compile_definitions(vision_accuracy PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(vision_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)


# the labelled data sets, ground truth and fitting (renders frames: a few seconds)
qs_add_test(vision_eval_test SOURCES test/eval_test.cpp LIBS qs_vision_eval qs_testing TIMEOUT 60)
