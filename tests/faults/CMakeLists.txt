# The fault matrix of docs/reliability.md: multi-process tests, each on its own DDS domain,
# bounded in time, killing every process they start. Label "faults"; the long checks
# (20 runs of one seed) are built from the same sources with QS_LONG_CHECKS, carry the
# label "long" and run with ./quadsoccer test --long.
set(QS_MATCH_TOOLS quadsoccer-sim quadsoccer-robot quadsoccer-launch quadsoccer-monitor)
qs_add_test(determinism_test SOURCES determinism_test.cpp LIBS qs_itest TIMEOUT 240 LABELS faults)
add_dependencies(determinism_test ${QS_MATCH_TOOLS})
qs_add_test(determinism_long_test SOURCES determinism_test.cpp LIBS qs_itest TIMEOUT 1500 LABELS long)
target_compile_definitions(determinism_long_test PRIVATE QS_LONG_CHECKS)
add_dependencies(determinism_long_test ${QS_MATCH_TOOLS})
qs_add_test(robot_fault_test SOURCES robot_fault_test.cpp LIBS qs_itest TIMEOUT 180 LABELS faults)
add_dependencies(robot_fault_test ${QS_MATCH_TOOLS})
if(TARGET qs_itest AND TARGET quadsoccer-monitor)
  qs_add_test(start_fault_test SOURCES start_fault_test.cpp LIBS qs_itest TIMEOUT 150 LABELS faults)
  add_dependencies(start_fault_test ${QS_MATCH_TOOLS})
  qs_add_test(monitor_loss_test SOURCES monitor_loss_test.cpp LIBS qs_itest TIMEOUT 150 LABELS faults)
  add_dependencies(monitor_loss_test ${QS_MATCH_TOOLS})
endif()
qs_add_test(replay_diff_test SOURCES replay_diff_test.cpp LIBS qs_itest TIMEOUT 240 LABELS faults)
add_dependencies(replay_diff_test ${QS_MATCH_TOOLS} quadsoccer-replay)
if(TARGET quadsoccer-monitor)
  qs_add_test(monitor_faults_test SOURCES monitor_faults_test.cpp
    LIBS qs_itest qs_monitor TIMEOUT 180 LABELS faults)
  add_dependencies(monitor_faults_test quadsoccer-monitor quadsoccer-replay)
endif()
qs_add_test(rogue_sample_test SOURCES rogue_sample_test.cpp LIBS qs_itest TIMEOUT 180 LABELS faults)
add_dependencies(rogue_sample_test ${QS_MATCH_TOOLS})
