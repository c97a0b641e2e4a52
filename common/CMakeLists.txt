# common/: the DDS layer, configuration loading and small utilities. Knows nothing of
# sim/ or services/.
add_library(qs_common STATIC
  dds/dds.cpp
  dds/discovery.cpp
  dds/raw.cpp
  dds/cdr.cpp
  config/yaml_config.cpp
  config/match_config.cpp
  util/robot_id.cpp)
target_include_directories(qs_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_common PUBLIC qs_idl CycloneDDS::ddsc yaml-cpp Threads::Threads)
target_compile_options(qs_common PRIVATE ${QS_WARNINGS})

qs_add_test(common_test
  SOURCES test/dds_test.cpp test/idl_roundtrip_test.cpp test/config_test.cpp test/cdr_test.cpp
  LIBS qs_common qs_testing)

add_library(qs_testing STATIC testing/test_domain.cpp)
target_link_libraries(qs_testing PUBLIC qs_common)
target_compile_definitions(qs_testing PRIVATE QS_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" QS_DEFAULT_BINARY_DIR="${PROJECT_BINARY_DIR}")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model/CMakeLists.txt)
  add_subdirectory(model)
endif()

qs_add_test(raw_test SOURCES test/raw_test.cpp LIBS qs_common qs_testing)
