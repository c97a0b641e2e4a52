# qs_physics: the simulator's rigid-body world (ODE behind physics_world.hpp).
add_library(qs_physics STATIC physics_world.cpp)
target_link_libraries(qs_physics PUBLIC qs_model qs_util PRIVATE PkgConfig::ODE)
target_compile_options(qs_physics PRIVATE ${QS_WARNINGS})

qs_add_test(physics_ball_test SOURCES test/ball_test.cpp LIBS qs_physics TIMEOUT 60)
qs_add_test(physics_robot_test SOURCES test/robot_test.cpp LIBS qs_physics TIMEOUT 60)
qs_add_test(physics_determinism_test SOURCES test/determinism_test.cpp LIBS qs_physics TIMEOUT 60)

# a program that prints figures, not a test
add_executable(physics_bench bench/physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE qs_physics CLI11::CLI11)
target_compile_options(physics_bench PRIVATE ${QS_WARNINGS})
