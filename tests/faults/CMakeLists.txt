# Fault tests (issue 10): bad input refused before anything starts, a failed start, a lost
# monitor. Multi-process, each on its own DDS domain, bounded in time; every process they
# start is stopped by PID however the test ends. Label: faults.
if(TARGET qs_itest AND TARGET quadsoccer-monitor)
  qs_add_test(start_fault_test SOURCES start_fault_test.cpp LIBS qs_itest TIMEOUT 150 LABELS faults)
  add_dependencies(start_fault_test quadsoccer-sim quadsoccer-robot quadsoccer-monitor quadsoccer-launch)
  qs_add_test(monitor_loss_test SOURCES monitor_loss_test.cpp LIBS qs_itest TIMEOUT 150 LABELS faults)
  add_dependencies(monitor_loss_test quadsoccer-sim quadsoccer-robot quadsoccer-monitor quadsoccer-launch)
endif()
