# sim/: the referee-simulator. world (scenario state), physics (ODE, behind an interface),
# referee (game-state machine and rules), render (cameras), bridge (DDS adapter), app.
foreach(d physics referee render bridge app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
