# A team library: one new role and one new predicate (docs/your-team.md, step b). Built with
# the project (examples/CMakeLists.txt), or on its own against an installed quadsoccer:
#   cmake -S examples/my_team -B BUILD -DCMAKE_PREFIX_PATH=PREFIX && cmake --build BUILD
cmake_minimum_required(VERSION 3.22)
if(NOT TARGET qs_team_api)
  project(my_team LANGUAGES CXX)
  find_package(quadsoccer REQUIRED)
endif()
quadsoccer_add_team(my_team my_team.cpp)
