# The web viewer in headless Chromium (the DevTools protocol over a WebSocket of our own).
# RUN_SERIAL: a browser, a match and the viewer share the two cores with nothing else, so the
# 20 states per second and the 1 s bound they assert measure the viewer, not the neighbours.
add_executable(viewer_browser_test browser_test.cpp cdp_client.cpp)
target_compile_options(viewer_browser_test PRIVATE ${QS_WARNINGS})
target_include_directories(viewer_browser_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(viewer_browser_test PRIVATE qs_testing qs_recording qs_dds PkgConfig::HTTPLIB
  GTest::gtest GTest::gtest_main)
gtest_discover_tests(viewer_browser_test DISCOVERY_TIMEOUT 30
  PROPERTIES TIMEOUT 300 LABELS "integration;browser" RUN_SERIAL TRUE
  ENVIRONMENT "QS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_dependencies(viewer_browser_test quadsoccer-view quadsoccer-launch quadsoccer-sim
  quadsoccer-robot quadsoccer-monitor)
