# qs_sim_core: one tick of the simulator (physics, referee, cameras) in plain C++; no DDS.
add_library(qs_sim_core STATIC sim_world.cpp)
target_link_libraries(qs_sim_core PUBLIC qs_physics qs_referee qs_render qs_model qs_config qs_util)
target_compile_options(qs_sim_core PRIVATE ${QS_WARNINGS})

qs_add_test(sim_core_test SOURCES test/camera_schedule_test.cpp test/sim_world_test.cpp LIBS qs_sim_core TIMEOUT 60)
