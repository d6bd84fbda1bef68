# Host-side helpers shared by the runtime modules (header-only): fork-join and host threads.
add_executable(tessera_util_tests ParallelTest.cpp)
target_include_directories(tessera_util_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_util_tests PRIVATE GTest::gtest_main Threads::Threads)
include(GoogleTest)
gtest_discover_tests(tessera_util_tests DISCOVERY_TIMEOUT 60)
