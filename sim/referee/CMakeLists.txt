# qs_referee: the referee as plain C++ (no DDS, no physics): a game-state machine and one
# small class per rule. The bridge feeds it world snapshots and applies its actions.
add_library(qs_referee STATIC
  referee.cpp
  kickoff_formation.cpp
  goal_rule.cpp
  ball_touch_rule.cpp
  ball_stuck_rule.cpp
  fallen_robot_rule.cpp
  lost_robot_rule.cpp
  match_clock.cpp)
target_link_libraries(qs_referee PUBLIC qs_config qs_model Eigen3::Eigen)
target_compile_options(qs_referee PRIVATE ${QS_WARNINGS})

qs_add_test(referee_test
  SOURCES
    test/kickoff_formation_test.cpp
    test/goal_rule_test.cpp
    test/ball_touch_rule_test.cpp
    test/ball_stuck_rule_test.cpp
    test/fallen_robot_rule_test.cpp
    test/lost_robot_rule_test.cpp
    test/match_clock_test.cpp
    test/referee_test.cpp
  LIBS qs_referee)
