# Fault tests (issue 10): multi-process, each on its own DDS domain, bounded, labelled faults.
if(TARGET quadsoccer-monitor)
  qs_add_test(monitor_faults_test SOURCES monitor_faults_test.cpp
    LIBS qs_itest qs_monitor SQLite::SQLite3 TIMEOUT 180 LABELS faults)
  add_dependencies(monitor_faults_test quadsoccer-monitor quadsoccer-replay)
endif()
