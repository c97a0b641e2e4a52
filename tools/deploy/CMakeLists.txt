# quadsoccer-deploy: `./quadsoccer deploy plan FILE`: per host DDS configuration, commands and
# systemd units for one match across several hosts.
add_library(qs_deploy_plan STATIC deploy_plan.cpp)
target_link_libraries(qs_deploy_plan PUBLIC qs_config qs_dds)
target_compile_options(qs_deploy_plan PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-deploy main.cpp)
target_link_libraries(quadsoccer-deploy PRIVATE qs_deploy_plan CLI11::CLI11)
target_compile_options(quadsoccer-deploy PRIVATE ${QS_WARNINGS})
set_target_properties(quadsoccer-deploy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

qs_add_test(deploy_plan_test SOURCES test/deploy_plan_test.cpp LIBS qs_deploy_plan qs_testing)
