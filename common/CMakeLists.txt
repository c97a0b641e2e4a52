# common/: the vocabulary and small utilities (qs_util), configuration loading (qs_config)
# and the DDS layer (qs_dds). Knows nothing of sim/ or services/. Only qs_dds links
# Cyclone DDS and the IDL types: plain libraries link qs_util and qs_config alone.
add_library(qs_util STATIC util/game.cpp util/robot_id.cpp util/run_summary.cpp util/data_dir.cpp
  util/camera_noise.cpp util/log.cpp util/plot.cpp)
# build-tree programs find deploy/ in the source tree; installed ones in ../share/quadsoccer
set_property(SOURCE util/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  QS_SOURCE_TREE_DIR="${PROJECT_SOURCE_DIR}" QS_BUILD_TREE_DIR="${PROJECT_BINARY_DIR}")
target_include_directories(qs_util PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${QS_INSTALL_INCLUDE}>)
target_link_libraries(qs_util PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  spdlog::spdlog CLI11::CLI11)
target_compile_options(qs_util PRIVATE ${QS_WARNINGS})

add_library(qs_config STATIC config/yaml_config.cpp config/referee_config.cpp config/match_config.cpp
  config/deployment_config.cpp)
target_link_libraries(qs_config PUBLIC qs_util yaml-cpp)
target_compile_options(qs_config PRIVATE ${QS_WARNINGS})

add_library(qs_dds STATIC dds/dds.cpp dds/config_merge.cpp dds/discovery.cpp dds/raw.cpp dds/cdr.cpp
  dds/security.cpp)
# DDS Security's plugins: Debian keeps them in libddsc's own folder, off the loader's path
find_path(QS_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
  NO_DEFAULT_PATH)
if(QS_DDS_SECURITY_PLUGIN_DIR)
  set_property(SOURCE dds/security.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    QS_DDS_SECURITY_PLUGIN_DIR="${QS_DDS_SECURITY_PLUGIN_DIR}")
endif()
target_link_libraries(qs_dds PUBLIC qs_util qs_idl CycloneDDS::ddsc Threads::Threads PRIVATE tinyxml2::tinyxml2)
target_compile_options(qs_dds PRIVATE ${QS_WARNINGS})

qs_add_test(common_test
  SOURCES test/dds_test.cpp test/idl_roundtrip_test.cpp test/config_test.cpp test/referee_config_test.cpp
    test/match_config_test.cpp test/cdr_test.cpp test/config_merge_test.cpp
  LIBS qs_dds qs_config qs_testing)

add_library(qs_testing STATIC testing/test_domain.cpp testing/child_process.cpp)
target_link_libraries(qs_testing PUBLIC qs_dds)
target_compile_definitions(qs_testing PRIVATE QS_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QS_DEFAULT_BINARY_DIR="${PROJECT_BINARY_DIR}")

add_subdirectory(recording)
add_subdirectory(testkit)
# installed (component dev): these libraries and every header of common/
qs_install_dev(TARGETS qs_util qs_config qs_dds qs_testing HEADERS)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/CMakeLists.txt)
  add_subdirectory(model)
endif()

qs_add_test(raw_test SOURCES test/raw_test.cpp LIBS qs_dds qs_testing)
