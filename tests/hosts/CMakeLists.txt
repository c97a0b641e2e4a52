# One match across three hosts made of network namespaces (root only; skipped otherwise).
qs_add_test(three_hosts_test SOURCES three_hosts_test.cpp LIBS qs_itest qs_recording qs_config
  TIMEOUT 240 LABELS faults)
add_dependencies(three_hosts_test quadsoccer-sim quadsoccer-robot quadsoccer-monitor
  quadsoccer-launch quadsoccer-deploy)
