# tests/architecture: checks on the source tree itself (the include rule of
# docs/architecture.md, the code format).
qs_add_test(include_rule_test SOURCES include_rule_test.cpp LIBS qs_testing)
qs_add_test(format_test SOURCES format_test.cpp LIBS qs_testing TIMEOUT 180)
add_dependencies(include_rule_test physics_ball_test referee_test render_test sim_core_test strategy_test
  vision_test locomotion_test model_test common_test)
# no IDL enumerator is named like a macro of the C library (CLOCK_REALTIME, EOF, ...)
add_test(NAME IdlNames.NoEnumeratorIsNamedLikeACLibraryMacro
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_C_COMPILER} -DIDL_DIR=${PROJECT_SOURCE_DIR}/idl
    -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/idl_names.cmake)
set_tests_properties(IdlNames.NoEnumeratorIsNamedLikeACLibraryMacro PROPERTIES LABELS unit TIMEOUT 60)
# the tree stands alone: no reference to notes or paths a clone lacks, the paper cited, LICENSE
qs_add_test(standalone_test SOURCES standalone_test.cpp LIBS qs_testing TIMEOUT 60)
