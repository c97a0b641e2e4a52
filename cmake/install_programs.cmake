# `cmake --install BUILD [--prefix P]`: the programs into P/bin, the data they read into
# P/share/quadsoccer (deploy/: matches, fields, robots, rules, calibration, experiments,
# hosts; the learning experiment's tool; DDS Security's set-up script; the plot script)
# and the docs into P/share/doc/quadsoccer. An installed program finds its data through ../share/quadsoccer
# next to its own folder (common/util/data_dir.hpp), so it runs from the installed files
# alone. The web viewer's files and the DDS loopback configuration are compiled into the
# programs. Headers, libraries and the CMake package are the `dev` component's.
include(GNUInstallDirs)

# QS_INSTALLED_PROGRAMS: set in the top-level CMakeLists.txt (the tests loop over it too)
foreach(t ${QS_INSTALLED_PROGRAMS})
  if(TARGET ${t})
    install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  endif()
endforeach()

# the front command of the installed layout (`quadsoccer match`, ...)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/quadsoccer-installed.sh
  DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME quadsoccer COMPONENT runtime)

set(QS_DATA_DEST ${CMAKE_INSTALL_DATADIR}/quadsoccer)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy DESTINATION ${QS_DATA_DEST} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/experiment DESTINATION ${QS_DATA_DEST}/tools
  COMPONENT runtime PATTERN __pycache__ EXCLUDE)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/services/robot/strategy/tools/match_report.py
  DESTINATION ${QS_DATA_DEST}/tools COMPONENT runtime)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/secure_init.sh
  ${PROJECT_SOURCE_DIR}/scripts/qs_plot.py  # the figures of gait_stability and calibrate
  DESTINATION ${QS_DATA_DEST}/scripts COMPONENT runtime)

install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
  DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
  COMPONENT runtime)
