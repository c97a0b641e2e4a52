# qs_testkit: GoogleTest support for multi-process tests (testkit.hpp); qs_testkit_main: a
# gtest main that first moves the test into a loopback-only network namespace.
add_library(qs_testkit STATIC testkit.cpp)
target_link_libraries(qs_testkit PUBLIC qs_testing qs_recording GTest::gtest)
target_compile_options(qs_testkit PRIVATE ${QS_WARNINGS})
add_library(qs_testkit_main STATIC testkit_main.cpp)
target_link_libraries(qs_testkit_main PUBLIC GTest::gtest)
target_compile_options(qs_testkit_main PRIVATE ${QS_WARNINGS})
qs_install_dev(TARGETS qs_testkit qs_testkit_main)  # installed (component dev)

qs_add_test(testkit_test SOURCES test/testkit_test.cpp LIBS qs_testkit TIMEOUT 60)
