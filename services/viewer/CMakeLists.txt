# services/viewer: quadsoccer-view, the web viewer of live matches and recordings
# (docs/viewer.md). The page's files (web/) are embedded in the binary at build time.
# Debian's cpp-httplib: the header and its compiled part (libcpp-httplib)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(QS_VIEWER_WEB index.html viewer.js viewer.css)
set(web_files "")
foreach(f ${QS_VIEWER_WEB})
  list(APPEND web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/${f})
endforeach()
string(REPLACE ";" "," web_list "${QS_VIEWER_WEB}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DFILES=${web_list}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "embedding the viewer's page")

add_library(qs_viewer STATIC view_json.cpp match_context.cpp recording_source.cpp live_source.cpp
  http_server.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_include_directories(qs_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_viewer PUBLIC qs_recording qs_dds qs_config qs_model qs_strategy
  PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(qs_viewer PRIVATE ${QS_WARNINGS})

add_executable(quadsoccer-view viewer_main.cpp)
target_link_libraries(quadsoccer-view PRIVATE qs_viewer CLI11::CLI11)
target_compile_options(quadsoccer-view PRIVATE ${QS_WARNINGS})
# ENABLE_EXPORTS: a team library it loads (its role names) resolves the strategy's symbols here
set_target_properties(quadsoccer-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  ENABLE_EXPORTS ON)

qs_add_test(viewer_test SOURCES test/viewer_test.cpp LIBS qs_viewer qs_testing)
add_dependencies(viewer_test quadsoccer-view)

add_executable(viewer_bench bench/viewer_bench.cpp)
target_link_libraries(viewer_bench PRIVATE qs_viewer CLI11::CLI11)
target_compile_options(viewer_bench PRIVATE ${QS_WARNINGS})
set_target_properties(viewer_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
