# scripts/qs_plot.py (matplotlib) on small data files, with the Debian interpreter whose
# python3-matplotlib ./quadsoccer installs.
find_program(QS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME Plots.QsPlot COMMAND ${QS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py)
set_tests_properties(Plots.QsPlot PROPERTIES TIMEOUT 120 LABELS unit
  ENVIRONMENT "QS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
