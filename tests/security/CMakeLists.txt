# DDS Security (docs/security.md): real participants under Cyclone's security plugins with
# the files of scripts/secure_init.sh; each test on its own DDS domain, bounded in time.
# The files of a 2 v 1 match are made once per run (fixture qs_secure_files) and only read.
set(QS_SECURE_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/secure)
add_test(NAME security_files
  COMMAND sh -c "rm -rf '${QS_SECURE_TEST_DIR}' && '${PROJECT_SOURCE_DIR}/scripts/secure_init.sh' '${QS_SECURE_TEST_DIR}' --red 2 --blue 1")
set_tests_properties(security_files PROPERTIES FIXTURES_SETUP qs_secure_files TIMEOUT 120
  LABELS security)
qs_add_test(security_test SOURCES security_test.cpp LIBS qs_itest TIMEOUT 180 LABELS security
  PROPERTIES FIXTURES_REQUIRED qs_secure_files)
target_compile_definitions(security_test PRIVATE QS_SECURE_TEST_DIR="${QS_SECURE_TEST_DIR}")
add_dependencies(security_test quadsoccer-robot)
qs_add_test(secure_match_test SOURCES secure_match_test.cpp LIBS qs_itest TIMEOUT 240 LABELS security
  PROPERTIES FIXTURES_REQUIRED qs_secure_files)
target_compile_definitions(secure_match_test PRIVATE QS_SECURE_TEST_DIR="${QS_SECURE_TEST_DIR}")
add_dependencies(secure_match_test quadsoccer-sim quadsoccer-robot quadsoccer-launch)
