# Multi-process tests: every one has a timeout, its own DDS domain and kills its children.
add_library(qs_itest STATIC harness.cpp)
target_link_libraries(qs_itest PUBLIC qs_testing)
target_compile_options(qs_itest PRIVATE ${QS_WARNINGS})

qs_add_test(match_test SOURCES match_test.cpp LIBS qs_itest TIMEOUT 300 LABELS integration)
add_dependencies(match_test quadsoccer-sim quadsoccer-robot)
qs_add_test(bad_input_test SOURCES bad_input_test.cpp LIBS qs_itest TIMEOUT 120 LABELS integration)
add_dependencies(bad_input_test quadsoccer-sim quadsoccer-robot quadsoccer-launch)
if(TARGET quadsoccer-monitor)
  qs_add_test(isolation_test SOURCES isolation_test.cpp LIBS qs_itest SQLite::SQLite3 TIMEOUT 180 LABELS integration)
  add_dependencies(isolation_test quadsoccer-sim quadsoccer-robot quadsoccer-monitor)
endif()
