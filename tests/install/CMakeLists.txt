# The installed layout: cmake --install into a prefix (default suite) and the Debian package
# unpacked into a clean root (long), each playing a short match from the installed files.
set(QS_INSTALL_TEST_DEFS QS_CMAKE="${CMAKE_COMMAND}" QS_CPACK="${CMAKE_CPACK_COMMAND}"
  QS_VERSION="${PROJECT_VERSION}")
qs_add_test(install_test SOURCES install_test.cpp LIBS qs_testing TIMEOUT 180)
target_compile_definitions(install_test PRIVATE ${QS_INSTALL_TEST_DEFS})
qs_add_test(package_test SOURCES package_test.cpp LIBS qs_testing TIMEOUT 420 LABELS long)
target_compile_definitions(package_test PRIVATE ${QS_INSTALL_TEST_DEFS})
