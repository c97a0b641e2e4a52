# qs_render: the simulator's head cameras (a CPU ray caster, no ODE, no OpenCV).
add_library(qs_render STATIC camera_renderer.cpp scene.cpp)
target_link_libraries(qs_render PUBLIC qs_model qs_util Eigen3::Eigen)
# -fno-math-errno: std::sqrt becomes one instruction (no errno branch); results unchanged
target_compile_options(qs_render PRIVATE ${QS_WARNINGS} -fno-math-errno)

qs_add_test(render_test SOURCES test/geometry_test.cpp test/lighting_test.cpp LIBS qs_render TIMEOUT 60)

# a program that prints figures, not a test
add_executable(render_bench bench/render_bench.cpp)
target_link_libraries(render_bench PRIVATE qs_render CLI11::CLI11)
target_compile_options(render_bench PRIVATE ${QS_WARNINGS})
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# writes example frames and label images as PNG (docs/img)
add_executable(render_dump tools/render_dump.cpp)
target_link_libraries(render_dump PRIVATE qs_render qs_opencv CLI11::CLI11)
target_compile_options(render_dump PRIVATE ${QS_WARNINGS})
target_compile_definitions(render_dump PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(render_dump PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# the physics' link frames are the model's (what the simulator's conversion relies on)
if(TARGET qs_physics)
  qs_add_test(render_physics_test SOURCES test/physics_agreement_test.cpp LIBS qs_render qs_physics TIMEOUT 60)
endif()
