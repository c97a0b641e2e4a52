# qs_strategy: world model, self-localisation, predicates, weighted rules and their
# learning, the fixed four-point model, role behaviours (docs/strategy.md). Plain C++: no
# DDS; the robot program adapts its inputs and outputs.
add_library(qs_strategy STATIC
  geometry.cpp
  self_localiser.cpp
  world_model.cpp
  predicates.cpp
  rule_set.cpp
  rule_learning.cpp
  play_geometry.cpp
  behaviours.cpp
  fixed_model.cpp
  strategy.cpp)
target_link_libraries(qs_strategy PUBLIC qs_config qs_model Eigen3::Eigen yaml-cpp)
target_compile_options(qs_strategy PRIVATE ${QS_WARNINGS})

qs_add_test(strategy_test
  SOURCES
    test/synthetic_world.cpp
    test/rule_learning_test.cpp
    test/rule_set_test.cpp
    test/predicates_test.cpp
    test/world_model_test.cpp
    test/self_localiser_test.cpp
    test/fixed_model_test.cpp
    test/play_geometry_test.cpp
    test/behaviours_test.cpp
    test/strategy_test.cpp
  LIBS qs_strategy)

add_executable(strategy_bench tools/strategy_bench.cpp test/synthetic_world.cpp)
target_link_libraries(strategy_bench PRIVATE qs_strategy)
target_compile_options(strategy_bench PRIVATE ${QS_WARNINGS})

# offline replay of a match's localisation traces against its recorded ground truth
