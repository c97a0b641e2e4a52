# services/robot/vision: the paper's onboard vision as a plain library, its CLI,
# its benchmark and its tests. No DDS here; the robot app
# converts its percepts to the IDL types (services/robot/app/robot_msg.hpp).
add_library(qs_vision STATIC
  image.cpp
  image_header.cpp
  simd.cpp
  classify.cpp
  morphology.cpp
  components.cpp
  objects.cpp
  calibration.cpp
  identification.cpp
  pipeline.cpp
  cv_image.cpp
  overlay.cpp)
target_link_libraries(qs_vision PUBLIC qs_config qs_model qs_opencv Eigen3::Eigen yaml-cpp)
target_compile_options(qs_vision PRIVATE ${QS_WARNINGS})

# synthetic camera frames for the benchmark and the tests
add_library(qs_vision_synthetic STATIC tools/synthetic_scene.cpp)
target_link_libraries(qs_vision_synthetic PUBLIC qs_vision)
target_compile_options(qs_vision_synthetic PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-vision tools/vision_cli.cpp)
target_link_libraries(quadsoccer-vision PRIVATE qs_vision CLI11::CLI11)
target_compile_options(quadsoccer-vision PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# a benchmark prints figures; it is not a test
add_executable(vision_bench tools/vision_bench.cpp)
target_link_libraries(vision_bench PRIVATE qs_vision_synthetic CLI11::CLI11)
target_compile_options(vision_bench PRIVATE ${QS_WARNINGS})
set_target_properties(vision_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

qs_add_test(vision_test
  SOURCES test/classify_test.cpp test/morphology_test.cpp test/components_test.cpp test/objects_test.cpp
          test/identification_test.cpp test/calibration_test.cpp test/pipeline_test.cpp
          test/image_header_test.cpp
  LIBS qs_vision qs_vision_synthetic)
# counts heap allocations, so it gets a binary of its own
qs_add_test(vision_alloc_test SOURCES test/alloc_test.cpp LIBS qs_vision qs_vision_synthetic)
qs_add_test(vision_cli_test SOURCES test/vision_cli_test.cpp LIBS qs_vision qs_vision_synthetic qs_testing)
add_dependencies(vision_cli_test quadsoccer-vision quadsoccer-calibrate vision_accuracy)
target_compile_definitions(vision_cli_test PRIVATE QS_VISION_CLI="$<TARGET_FILE:quadsoccer-vision>"
  QS_CALIBRATE_CLI="$<TARGET_FILE:quadsoccer-calibrate>" QS_VISION_ACCURACY="$<TARGET_FILE:vision_accuracy>")

qs_install_dev(TARGETS qs_vision HEADERS)  # installed (component dev)
