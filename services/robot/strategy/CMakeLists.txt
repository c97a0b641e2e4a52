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
  team_api.cpp
  team_loader.cpp
  strategy.cpp)
target_link_libraries(qs_strategy PUBLIC qs_config qs_model Eigen3::Eigen yaml-cpp ${CMAKE_DL_LIBS})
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
    test/team_api_test.cpp
  LIBS qs_strategy)
# the loader's tests: the example team library, and one built against another team API
add_library(other_abi_team MODULE test/other_abi_team.cpp)
add_dependencies(strategy_test my_team other_abi_team)
target_compile_definitions(strategy_test PRIVATE
  QS_TEST_TEAM_DIR="${PROJECT_BINARY_DIR}/lib/quadsoccer/teams"
  QS_TEST_OTHER_ABI_TEAM="$<TARGET_FILE:other_abi_team>")
set_target_properties(strategy_test PROPERTIES ENABLE_EXPORTS ON)

add_executable(strategy_bench tools/strategy_bench.cpp test/synthetic_world.cpp)
target_link_libraries(strategy_bench PRIVATE qs_strategy)
target_compile_options(strategy_bench PRIVATE ${QS_WARNINGS})

# match_report.py's kick analysis on made-up ground truth (the Debian interpreter)
find_program(QS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME MatchReportKicks COMMAND ${QS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/match_report_test.py)
set_tests_properties(MatchReportKicks PROPERTIES LABELS unit TIMEOUT 60)

# offline replay of a match's localisation traces against its recorded ground truth

# qs_team_api: what a team library compiles against (team_api.hpp; cmake/QuadsoccerTeam.cmake)
add_library(qs_team_api INTERFACE)
target_include_directories(qs_team_api INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${QS_INSTALL_INCLUDE}>)
target_link_libraries(qs_team_api INTERFACE Eigen3::Eigen yaml-cpp)
qs_install_dev(TARGETS qs_strategy qs_team_api HEADERS)  # installed (component dev)
