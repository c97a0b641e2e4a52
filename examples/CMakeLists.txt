# The tutorial's code (docs/your-team.md), built with the project so that its tests run it.
include(${PROJECT_SOURCE_DIR}/cmake/QuadsoccerTeam.cmake)
add_subdirectory(my_team)
