# The robot process: DDS edge (robot_node), onboard program (vision, locomotion,
# behaviour), its scheduling (robot_scheduler: lockstep order or real-time threads), main.
add_library(qs_robot_app STATIC robot_node.cpp onboard_program.cpp robot_scheduler.cpp thread_priority.cpp)
target_link_libraries(qs_robot_app PUBLIC qs_dds qs_config qs_model qs_vision qs_locomotion qs_strategy)
target_compile_options(qs_robot_app PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-robot main.cpp)
target_link_libraries(quadsoccer-robot PRIVATE qs_robot_app CLI11::CLI11)
target_compile_options(quadsoccer-robot PRIVATE ${QS_WARNINGS})
# ENABLE_EXPORTS: a team library (team_loader.hpp) it loads resolves the strategy's symbols here
set_target_properties(quadsoccer-robot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  ENABLE_EXPORTS ON)

qs_add_test(robot_node_test SOURCES test/robot_node_test.cpp LIBS qs_robot_app qs_testing)
qs_add_test(robot_app_test SOURCES test/robot_msg_test.cpp test/robot_scheduler_test.cpp test/onboard_program_test.cpp
  LIBS qs_robot_app qs_testing)

qs_install_dev(TARGETS qs_robot_app HEADERS)  # installed (component dev)
