# SL compiler end-to-end tests: the standard shaders, group linking, messages, .tso files,
# the seed-corpus conformance (../shared/seed, skipped when absent), and GPU runs of
# generated kernels on a grid (operators, derivatives, masking, message passing).
include(GoogleTest)
set(seed_dir ${PROJECT_SOURCE_DIR}/../shared/seed)
add_executable(tessera_sl_tests StandardShadersTest.cpp FrontEndTest.cpp ConformanceTest.cpp
               OpacityTest.cpp)
target_link_libraries(tessera_sl_tests PRIVATE tessera_slc GTest::gtest_main)
target_compile_definitions(tessera_sl_tests PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TESSERA_SEED_DIR="${seed_dir}")
gtest_discover_tests(tessera_sl_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "sl.")

if(TARGET tessera_vk_testing)
  add_executable(tessera_sl_gpu_tests ShadeHarness.cpp GpuShadeTest.cpp)
  target_link_libraries(tessera_sl_gpu_tests PRIVATE tessera_slc tessera_vk_testing GTest::gtest_main)
  target_compile_definitions(tessera_sl_gpu_tests PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(tessera_sl_gpu_tests DISCOVERY_TIMEOUT 120 TEST_PREFIX "sl."
                       PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")
  # Instance specialisation on string values, through tessera_shade.
  add_executable(tessera_sl_strings_tests StringSpecialisationTest.cpp)
  target_link_libraries(tessera_sl_strings_tests PRIVATE tessera_shade tessera_vk_testing
                        GTest::gtest_main)
  gtest_discover_tests(tessera_sl_strings_tests DISCOVERY_TIMEOUT 120 TEST_PREFIX "sl."
                       PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")
  # filterstep() parameter lists, against integrals of the filters.
  add_executable(tessera_sl_filterstep_tests FilterstepParamsTest.cpp)
  target_link_libraries(tessera_sl_filterstep_tests PRIVATE tessera_shade tessera_vk_testing
                        GTest::gtest_main)
  gtest_discover_tests(tessera_sl_filterstep_tests DISCOVERY_TIMEOUT 120 TEST_PREFIX "sl."
                       PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")
endif()

if(TARGET tessera_vk_testing)
  # Uniform expressions once per grid: the linked GLSL, and values through tessera_shade.
  add_executable(tessera_sl_uniforms_tests UniformPrologueTest.cpp)
  target_link_libraries(tessera_sl_uniforms_tests PRIVATE tessera_shade tessera_vk_testing
                        GTest::gtest_main)
  gtest_discover_tests(tessera_sl_uniforms_tests DISCOVERY_TIMEOUT 120 TEST_PREFIX "sl."
                       PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")
endif()
