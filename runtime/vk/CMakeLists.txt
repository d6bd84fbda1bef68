# The Vulkan compute core. Nothing outside this folder includes <vulkan/vulkan.h>.
add_library(tessera_vk STATIC Context.cpp HostReserve.cpp)
target_include_directories(tessera_vk PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_vk PUBLIC tessera_spirv PRIVATE Vulkan::Vulkan Threads::Threads)

# GoogleTest helpers for GPU tests of every module (see testing/GpuTest.h).
add_library(tessera_vk_testing STATIC testing/GpuTest.cpp)
target_include_directories(tessera_vk_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_vk_testing PUBLIC tessera_vk tessera_spirv GTest::gtest)
# One cache for all test processes of this build tree (shared safely: atomic writes), so each
# test process does not recompile every kernel; see GpuTest.h.
target_compile_definitions(tessera_vk_testing
  PRIVATE TESSERA_TEST_CACHE_DEFAULT="${CMAKE_BINARY_DIR}/test-cache")

include(GoogleTest)
add_executable(tessera_vk_tests ContextTest.cpp)
target_link_libraries(tessera_vk_tests PRIVATE tessera_vk_testing GTest::gtest_main)
gtest_discover_tests(tessera_vk_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")

# Fixed-cost measurements (context, pipeline, submit, dispatch); not a test.
add_executable(tessera_vk_overhead tools/vk_overhead.cpp)
target_link_libraries(tessera_vk_overhead PRIVATE tessera_vk tessera_spirv)
