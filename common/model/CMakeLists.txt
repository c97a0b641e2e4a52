# qs_model: the robot's and the field's fixed descriptions (deploy/robots, deploy/fields),
# shared by the simulator and the robot program.
add_library(qs_model STATIC robot_model.cpp field_model.cpp)
target_link_libraries(qs_model PUBLIC qs_config Eigen3::Eigen yaml-cpp)
target_compile_options(qs_model PRIVATE ${QS_WARNINGS})

qs_add_test(model_test
  SOURCES test/robot_model_test.cpp test/field_model_test.cpp
  LIBS qs_model)

qs_install_dev(TARGETS qs_model)  # installed (component dev)
