# tools/: programs and tool libraries that may use any layer (the renderer, recordings,
# the robots' libraries); nothing in common/, sim/ or services/ depends on them.
add_subdirectory(vision_eval)
add_subdirectory(localisation_replay)
add_subdirectory(config_doc)
add_subdirectory(deploy)
