# What `cmake --install` puts in the `dev` component, for programs built outside the project
# against the installed quadsoccer (find_package(quadsoccer); docs/your-team.md): the static
# libraries an external robot, a team library and a test-kit test need, exported as
# quadsoccer::<name> targets, their headers under include/quadsoccer (the same paths as in
# the source tree), the IDL and the generated C types, and the package configuration.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(QS_INSTALL_INCLUDE ${CMAKE_INSTALL_INCLUDEDIR}/quadsoccer)
set(QS_INSTALL_CMAKE ${CMAKE_INSTALL_LIBDIR}/cmake/quadsoccer)

# qs_install_dev(TARGETS t... [HEADERS]): the module's libraries into the export set; with
# HEADERS also every *.hpp below the calling folder (test, tools and bench folders left out).
function(qs_install_dev)
  cmake_parse_arguments(A "HEADERS" "" "TARGETS" ${ARGN})
  if(A_TARGETS)
    foreach(t ${A_TARGETS})  # quadsoccer::util for qs_util
      string(REGEX REPLACE "^qs_" "" exported ${t})
      set_target_properties(${t} PROPERTIES EXPORT_NAME ${exported})
    endforeach()
    install(TARGETS ${A_TARGETS} EXPORT quadsoccerTargets COMPONENT dev
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/quadsoccer
      INCLUDES DESTINATION ${QS_INSTALL_INCLUDE})
  endif()
  if(A_HEADERS)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
    install(DIRECTORY ./ DESTINATION ${QS_INSTALL_INCLUDE}/${rel} COMPONENT dev
      FILES_MATCHING PATTERN "*.hpp"
      PATTERN test EXCLUDE PATTERN tools EXCLUDE PATTERN bench EXCLUDE)
  endif()
endfunction()

# The export set and the package configuration; called once, after every module.
function(qs_install_package)
  install(EXPORT quadsoccerTargets NAMESPACE quadsoccer:: DESTINATION ${QS_INSTALL_CMAKE}
    COMPONENT dev)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quadsoccerConfig.cmake.in
    ${PROJECT_BINARY_DIR}/quadsoccerConfig.cmake INSTALL_DESTINATION ${QS_INSTALL_CMAKE})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadsoccerConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/quadsoccerConfig.cmake
    ${PROJECT_BINARY_DIR}/quadsoccerConfigVersion.cmake
    ${PROJECT_SOURCE_DIR}/cmake/QuadsoccerTeam.cmake
    DESTINATION ${QS_INSTALL_CMAKE} COMPONENT dev)
endfunction()
