# A robot program of its own and its test (docs/your-team.md, step c), built against an
# installed quadsoccer:
#   cmake -S examples/external_robot -B BUILD -DCMAKE_PREFIX_PATH=PREFIX
#         [-DQUADSOCCER_PROGRAMS_DIR=DIR] [-DQUADSOCCER_DATA_DIR=DIR]
#   cmake --build BUILD && ctest --test-dir BUILD
cmake_minimum_required(VERSION 3.22)
project(external_robot LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(quadsoccer REQUIRED)

# the DDS edge of a robot (RobotNode), the onboard vision and the crawl gait
add_executable(external_robot external_robot.cpp)
target_link_libraries(external_robot PRIVATE quadsoccer::robot_app quadsoccer::vision
  quadsoccer::locomotion)

# its test, on the test kit: a short match with the robot as red/3, checked from the recording
set(QUADSOCCER_PROGRAMS_DIR ${QUADSOCCER_PREFIX} CACHE PATH
  "folder whose bin/ holds quadsoccer-launch and the other programs")
set(QUADSOCCER_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. CACHE PATH
  "working folder of the match: its deploy/ and examples/ files")
enable_testing()
add_executable(external_robot_test external_robot_test.cpp)
target_link_libraries(external_robot_test PRIVATE quadsoccer::testkit quadsoccer::testkit_main)
add_test(NAME external_robot_test COMMAND external_robot_test)
set_tests_properties(external_robot_test PROPERTIES TIMEOUT 200 ENVIRONMENT
  "QS_BINARY_DIR=${QUADSOCCER_PROGRAMS_DIR};QS_SOURCE_DIR=${QUADSOCCER_DATA_DIR};QS_EXTERNAL_ROBOT=$<TARGET_FILE:external_robot>")
