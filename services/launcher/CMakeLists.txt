# The launcher: `./quadsoccer match`.
add_executable(quadsoccer-launch main.cpp match_run.cpp process_group.cpp preflight.cpp)
# the robots' and the simulator's own loaders check the match's files before anything starts
target_link_libraries(quadsoccer-launch PRIVATE qs_dds qs_config qs_model qs_vision qs_strategy qs_recording CLI11::CLI11 yaml-cpp)
target_compile_options(quadsoccer-launch PRIVATE ${QS_WARNINGS})
# ENABLE_EXPORTS: a team library (team_loader.hpp) it loads resolves the strategy's symbols here
set_target_properties(quadsoccer-launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  ENABLE_EXPORTS ON)
