# tests/: what spans processes (integration tests) and the benchmark programs.
add_executable(dds_latency_bench bench/dds_latency_bench.cpp)
target_link_libraries(dds_latency_bench PRIVATE qs_dds CLI11::CLI11)
target_compile_options(dds_latency_bench PRIVATE ${QS_WARNINGS})
set_target_properties(dds_latency_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_executable(match_bench bench/match_bench.cpp)
target_link_libraries(match_bench PRIVATE qs_testing nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(match_bench PRIVATE ${QS_WARNINGS})
set_target_properties(match_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(recording_bench bench/recording_bench.cpp)
target_link_libraries(recording_bench PRIVATE qs_recording CLI11::CLI11)
target_compile_options(recording_bench PRIVATE ${QS_WARNINGS})
set_target_properties(recording_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(architecture)
add_subdirectory(plots)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

add_subdirectory(recording)
add_subdirectory(hosts)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/faults/CMakeLists.txt)
  add_subdirectory(faults)
endif()

if(TARGET qs_itest)
  add_subdirectory(security)
endif()

if(TARGET quadsoccer-view)
  add_subdirectory(viewer)
endif()

if(TARGET quadsoccer-launch)
  add_subdirectory(experiment)
  add_subdirectory(tutorial)
endif()

if(TARGET quadsoccer-launch)
  add_subdirectory(install)
endif()

if(TARGET qs_locomotion AND TARGET qs_physics)
  add_subdirectory(gait)
endif()

# bad_input_test loops over every installed program's file (':'-separated), after every
# folder has made its programs
if(TARGET bad_input_test)
  set(qs_program_files "")
  foreach(t ${QS_INSTALLED_PROGRAMS} render_dump)
    if(TARGET ${t})
      list(APPEND qs_program_files "$<TARGET_FILE:${t}>")
      add_dependencies(bad_input_test ${t})
    endif()
  endforeach()
  list(JOIN qs_program_files ":" qs_program_files)
  target_compile_definitions(bad_input_test PRIVATE "QS_PROGRAM_FILES=\"${qs_program_files}\"")
endif()
