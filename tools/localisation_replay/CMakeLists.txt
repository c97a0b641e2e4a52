# tools/localisation_replay: runs the robots' self-localisation again over a recording
# (docs/localisation.md). A tool: it reads recordings (common/recording) and links the
# strategy library.
add_executable(localisation_replay localisation_replay.cpp)
target_link_libraries(localisation_replay PRIVATE qs_strategy qs_recording)
target_compile_options(localisation_replay PRIVATE ${QS_WARNINGS})
