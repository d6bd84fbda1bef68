# Hider tests on lavapipe with validation: synthetic shaded grids written straight into the
# shading ABI's buffers, so the hider is tested without the renderer or the compiler.
include(GoogleTest)
add_executable(tessera_hider_tests HiderTest.cpp OpaqueRasterTest.cpp SyntheticGrids.cpp)
target_link_libraries(tessera_hider_tests PRIVATE tessera_hider tessera_vk_testing tessera_kernels
                                                  GTest::gtest_main)
gtest_discover_tests(tessera_hider_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")

add_executable(tessera_display_tests DisplayTest.cpp)
target_link_libraries(tessera_display_tests PRIVATE tessera_output tessera_oiio
                                                    GTest::gtest_main)
gtest_discover_tests(tessera_display_tests DISCOVERY_TIMEOUT 60)

# Throughput of the hider on a synthetic 1080p frame (not a test: prints numbers).
add_executable(tessera_hider_bench HiderBench.cpp)
target_link_libraries(tessera_hider_bench PRIVATE tessera_hider tessera_kernels)
