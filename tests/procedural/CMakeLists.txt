# Procedurals (DelayedReadArchive, RunProgram, DynamicLoad), RiProcedural and RiTransformPoints
# through the C API, world-scoped objects; the render tests run on lavapipe with validation.

# The RunProgram and DynamicLoad procedurals the tests call, found on the procedural search
# path (this folder of the build tree).
add_executable(tessera_test_sphere_program sphere_program.cpp)
set_target_properties(tessera_test_sphere_program PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/procedurals)
add_library(tessera_test_sphere_module MODULE sphere_module.cpp)
target_link_libraries(tessera_test_sphere_module PRIVATE tessera_ri)
set_target_properties(tessera_test_sphere_module PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/procedurals)

add_executable(tessera_procedural_tests ProceduralTest.cpp)
target_link_libraries(tessera_procedural_tests PRIVATE tessera_runtime tessera_vk_testing
                                                       GTest::gtest_main)
target_compile_definitions(tessera_procedural_tests PRIVATE
  TESSERA_TEST_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders"
  TESSERA_PROCEDURAL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TESSERA_PROCEDURAL_TEST_BIN="${CMAKE_CURRENT_BINARY_DIR}/procedurals")
add_dependencies(tessera_procedural_tests tessera_test_sphere_program tessera_test_sphere_module)
if(TARGET tessera_shaders)
  add_dependencies(tessera_procedural_tests tessera_shaders)
endif()
include(GoogleTest)
gtest_discover_tests(tessera_procedural_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1" TIMEOUT 600)
