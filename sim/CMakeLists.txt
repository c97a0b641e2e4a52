# sim/: the referee-simulator. world (scenario state), physics (ODE, behind an interface),
# referee (game-state machine and rules), render (cameras), core (one DDS-free tick of
# them all), bridge (DDS adapter), app (the loop joining core and bridge).
foreach(d physics referee render core bridge app)
  # QS_SKIP_DIRS: folders left out of a developer's build while they are in progress
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt AND NOT d IN_LIST QS_SKIP_DIRS)
    add_subdirectory(${d})
  endif()
endforeach()
