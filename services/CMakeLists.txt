# services/: the robot program (vision, locomotion, strategy, app), the monitor and the
# launcher. Services do not include each other; they share idl/ and common/.
foreach(d robot/vision robot/locomotion robot/strategy robot/app monitor launcher)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
