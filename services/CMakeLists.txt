# services/: the robot program (vision, locomotion, strategy, app), the monitor and the
# launcher. Services do not include each other; they share idl/ and common/.
foreach(d robot/vision robot/locomotion robot/strategy robot/app monitor launcher viewer)
  # QS_SKIP_DIRS: folders left out of a developer's build while they are in progress
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt AND NOT d IN_LIST QS_SKIP_DIRS)
    add_subdirectory(${d})
  endif()
endforeach()
