# docs/your-team.md's three steps, run as written (tutorial_test.cpp). They play on the
# match files' default domain inside namespaces of their own.
qs_add_test(tutorial_test SOURCES tutorial_test.cpp LIBS qs_testkit qs_util TIMEOUT 300
  LABELS integration)
add_dependencies(tutorial_test quadsoccer-sim quadsoccer-robot quadsoccer-launch
  quadsoccer-monitor my_team)
# a team library's role names in the summary, the recording, replay --info and the viewer
if(TARGET qs_viewer)
  qs_add_test(role_names_test SOURCES role_names_test.cpp LIBS qs_testkit qs_viewer qs_recording
    TIMEOUT 300 LABELS integration)
  add_dependencies(role_names_test quadsoccer-sim quadsoccer-robot quadsoccer-launch
    quadsoccer-monitor quadsoccer-replay my_team)
endif()
