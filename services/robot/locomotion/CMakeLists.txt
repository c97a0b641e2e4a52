# qs_locomotion: the crawl gait, transitions, inverse kinematics, head control, kick and
# stand-up motions, fall detection (docs/paper.md, "Walking"). Plain C++: no DDS.
add_library(qs_locomotion STATIC
  motion_request.cpp
  gait_parameters.cpp
  leg_kinematics.cpp
  gait_pattern.cpp
  gait_limits.cpp
  gait_generator.cpp
  stability.cpp
  head_control.cpp
  fall_detector.cpp
  keyframe_motion.cpp
  locomotion.cpp)
target_include_directories(qs_locomotion PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${QS_INSTALL_INCLUDE}>)
target_link_libraries(qs_locomotion PUBLIC qs_model qs_config Eigen3::Eigen)
target_compile_options(qs_locomotion PRIVATE ${QS_WARNINGS})

# gait_stability: prints the stability table and draws docs/img/gait_stability.png
# (matplotlib, scripts/qs_plot.py)
add_executable(gait_stability tools/gait_stability.cpp)
target_link_libraries(gait_stability PRIVATE qs_locomotion CLI11::CLI11)
target_compile_options(gait_stability PRIVATE ${QS_WARNINGS})
set_target_properties(gait_stability PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

qs_add_test(locomotion_test
  SOURCES test/leg_kinematics_test.cpp test/gait_pattern_test.cpp test/gait_generator_test.cpp
          test/fall_detector_test.cpp test/keyframe_motion_test.cpp test/locomotion_test.cpp
  LIBS qs_locomotion)

qs_install_dev(TARGETS qs_locomotion HEADERS)  # installed (component dev)
