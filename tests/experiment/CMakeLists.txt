# `quadsoccer experiment` (tools/experiment, Python): tiny real experiments. One CTest entry
# per test class, so that CTest runs them side by side. The Debian interpreter: its packages
# (python3-yaml, python3-matplotlib) are the ones ./quadsoccer installs.
find_program(QS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(t ExperimentRun ExperimentResume ExperimentJobs ExperimentSelection ExperimentBadInput)
  add_test(NAME Experiment.${t} COMMAND ${QS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/experiment_test.py ${t})
  set_tests_properties(Experiment.${t} PROPERTIES TIMEOUT 180 LABELS integration
    ENVIRONMENT "QS_SOURCE_DIR=${PROJECT_SOURCE_DIR};QS_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()
