# services/monitor: the recorder (quadsoccer-monitor) and replay (quadsoccer-replay).
add_library(qs_monitor STATIC recorded_topics.cpp recorder.cpp replayer.cpp)
target_link_libraries(qs_monitor PUBLIC qs_recording qs_dds qs_config)
target_compile_options(qs_monitor PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-monitor monitor_main.cpp)
target_link_libraries(quadsoccer-monitor PRIVATE qs_monitor qs_strategy CLI11::CLI11 yaml-cpp)
target_compile_definitions(quadsoccer-monitor PRIVATE QS_VERSION="${PROJECT_VERSION}")
target_compile_options(quadsoccer-monitor PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-replay replay_main.cpp)
target_link_libraries(quadsoccer-replay PRIVATE qs_monitor qs_strategy CLI11::CLI11)
target_compile_options(quadsoccer-replay PRIVATE ${QS_WARNINGS})

# ENABLE_EXPORTS: a team library they load (its role and rule names, team_loader.hpp)
# resolves the strategy's symbols here
set_target_properties(quadsoccer-monitor quadsoccer-replay PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin ENABLE_EXPORTS ON)

qs_add_test(monitor_log_test SOURCES test/log_writer_test.cpp test/losses_test.cpp
  test/sample_block_test.cpp LIBS qs_monitor qs_testing)
qs_add_test(monitor_recorder_test SOURCES test/recorder_test.cpp LIBS qs_monitor qs_testing)
qs_add_test(monitor_process_test SOURCES test/monitor_process_test.cpp LIBS qs_monitor qs_testing
  LABELS integration TIMEOUT 60)
qs_add_test(replay_process_test SOURCES test/replay_process_test.cpp LIBS qs_monitor qs_testing
  LABELS integration TIMEOUT 60)
qs_add_test(monitor_analysis_test SOURCES test/localisation_error_test.cpp test/match_summary_test.cpp LIBS qs_monitor qs_testing)
qs_add_test(monitor_diff_test SOURCES test/log_diff_test.cpp LIBS qs_monitor qs_testing)
add_dependencies(monitor_diff_test quadsoccer-replay)
