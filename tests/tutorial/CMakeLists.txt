# docs/your-team.md's three steps, run as written (tutorial_test.cpp). They play on the
# match files' default domain inside namespaces of their own.
qs_add_test(tutorial_test SOURCES tutorial_test.cpp LIBS qs_testkit qs_util TIMEOUT 300
  LABELS integration)
add_dependencies(tutorial_test quadsoccer-sim quadsoccer-robot quadsoccer-launch
  quadsoccer-monitor my_team)
