# attribute(), option(), rendererinfo(), textureinfo() end to end: SL through tessera-shade,
# and RIB through the renderer, on lavapipe with the validation layer on.
add_executable(tessera_queries_tests QueriesShadeTest.cpp QueriesRenderTest.cpp)
target_link_libraries(tessera_queries_tests PRIVATE tessera_shade tessera_runtime
                      tessera_vk_testing GTest::gtest_main)
target_compile_definitions(tessera_queries_tests PRIVATE
  TESSERA_TEST_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")
if(TARGET tessera_shaders)
  add_dependencies(tessera_queries_tests tessera_shaders)
endif()
include(GoogleTest)
gtest_discover_tests(tessera_queries_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1" TIMEOUT 600)

# The tool's command line: --attribute / --option reach the shader.
add_test(NAME tessera_shade.attribute_flag
         COMMAND tessera-shade -g 1 1 ${CMAKE_CURRENT_SOURCE_DIR}/printquery.sl
                 --attribute user:foo float 3.5 --option user:pass string beauty --print Ci)
set_tests_properties(tessera_shade.attribute_flag PROPERTIES
  ENVIRONMENT "TESSERA_VALIDATION=1" PASS_REGULAR_EXPRESSION "Ci 0 0: 3.5 1 0\n")
