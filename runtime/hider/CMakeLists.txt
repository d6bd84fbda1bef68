# The hider: projection, binning, sampling, compositing and pixel filtering on the GPU
# (kernels/hide, kernels/filter), recorded by the host code here.
add_library(tessera_hider STATIC FilterRegions.cpp Hider.cpp Kernels.cpp)
target_include_directories(tessera_hider PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_hider PUBLIC tessera_vk PRIVATE tessera_spirv tessera_kernels)

add_executable(tessera_filter_regions_tests FilterRegionsTest.cpp)
target_link_libraries(tessera_filter_regions_tests PRIVATE tessera_hider GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(tessera_filter_regions_tests DISCOVERY_TIMEOUT 60)
