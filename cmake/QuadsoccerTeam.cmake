# quadsoccer_add_team(NAME SOURCES...): builds a team library lib<NAME>.so
# (services/robot/strategy/team_api.hpp) into <build>/lib/quadsoccer/teams, where the
# project's programs look for it when they run from that build
# (services/robot/strategy/team_loader.hpp; elsewhere: QS_TEAM_PATH). Compiled against the
# strategy's headers only: it calls the strategy inside the program that loads it (the
# robot and the launcher export their symbols). Works in the project's build and, through
# find_package(quadsoccer), against an installed quadsoccer.
function(quadsoccer_add_team name)
  add_library(${name} MODULE ${ARGN})
  target_compile_features(${name} PRIVATE cxx_std_20)
  if(TARGET qs_team_api)
    target_link_libraries(${name} PRIVATE qs_team_api)
  else()
    target_link_libraries(${name} PRIVATE quadsoccer::team_api)
  endif()
  set_target_properties(${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/quadsoccer/teams)
endfunction()
