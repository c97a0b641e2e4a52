# The web viewer in headless Chromium (the DevTools protocol over a WebSocket of our own).
qs_add_test(viewer_browser_test SOURCES browser_test.cpp cdp_client.cpp
  LIBS qs_testing qs_recording qs_dds PkgConfig::HTTPLIB TIMEOUT 300 LABELS "integration;browser")
target_include_directories(viewer_browser_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(viewer_browser_test quadsoccer-view quadsoccer-launch quadsoccer-sim
  quadsoccer-robot quadsoccer-monitor)
