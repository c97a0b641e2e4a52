# The recording tests: one real match is recorded once per run (the fixture "recorded_match",
# recorded_match_test), then only read: the robots' beliefs, the decoded tables, the CSV and
# MCAP exports (the MCAP through Foxglove's own libraries under node, tests/tools/mcap_check).
if(TARGET quadsoccer-monitor)
  qs_add_test(recorded_match_test SOURCES recorded_match_test.cpp LIBS qs_testkit
    TIMEOUT 200 LABELS integration PROPERTIES FIXTURES_SETUP recorded_match)
  add_dependencies(recorded_match_test quadsoccer-sim quadsoccer-robot quadsoccer-launch quadsoccer-monitor
    quadsoccer-replay)
  qs_add_test(recording_test SOURCES belief_test.cpp export_test.cpp blocks_test.cpp LIBS qs_testing
    qs_recording
    TIMEOUT 120 LABELS integration PROPERTIES FIXTURES_REQUIRED recorded_match)
  add_dependencies(recording_test quadsoccer-replay)
endif()
