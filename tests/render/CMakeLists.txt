# End-to-end tests of the REYES pipeline (issue 2): RIB text -> graphics state -> renderer ->
# pixels, on lavapipe with the validation layer on. Expectations are computed in the tests.
add_executable(tessera_render_tests RenderTest.cpp)
target_link_libraries(tessera_render_tests PRIVATE tessera_runtime tessera_vk_testing GTest::gtest_main)
target_compile_definitions(tessera_render_tests PRIVATE
  TESSERA_TEST_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")
if(TARGET tessera_shaders)
  add_dependencies(tessera_render_tests tessera_shaders)
endif()
include(GoogleTest)
gtest_discover_tests(tessera_render_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1" TIMEOUT 600)

# Shading groups specialised on the instances' string values (issue 3).
add_executable(tessera_render_string_tests StringSpecialisationRenderTest.cpp)
target_link_libraries(tessera_render_string_tests PRIVATE tessera_runtime tessera_vk_testing
                      GTest::gtest_main)
target_compile_definitions(tessera_render_string_tests PRIVATE
  TESSERA_TEST_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")
if(TARGET tessera_shaders)
  add_dependencies(tessera_render_string_tests tessera_shaders)
endif()
gtest_discover_tests(tessera_render_string_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1" TIMEOUT 600)

# The CLI on a malformed file: "file:line: error: ..." and a failing exit status.
add_test(NAME tessera_cli.bad_rib_exit_status COMMAND tessera ${CMAKE_CURRENT_SOURCE_DIR}/bad.rib)
set_tests_properties(tessera_cli.bad_rib_exit_status PROPERTIES WILL_FAIL TRUE)
add_test(NAME tessera_cli.bad_rib_message COMMAND tessera ${CMAKE_CURRENT_SOURCE_DIR}/bad.rib)
set_tests_properties(tessera_cli.bad_rib_message PROPERTIES
  PASS_REGULAR_EXPRESSION "bad.rib:3: error: .*bad.rib:4: error: ")

# The context is created while the frame's host work runs: a device that does not exist still
# gives the GPU error and exit status 3, after the primitives were split.
add_test(NAME tessera_cli.unknown_device_message
         COMMAND tessera --device no-such-device ${CMAKE_SOURCE_DIR}/bench/sphere_640x480.rib)
set_tests_properties(tessera_cli.unknown_device_message PROPERTIES
  PASS_REGULAR_EXPRESSION "tessera: GPU error: Vulkan: no device matches 'no-such-device'")
add_test(NAME tessera_cli.unknown_device_status
         COMMAND sh -c "\"$1\" --device no-such-device \"$2\"; test $? -eq 3" sh
                 $<TARGET_FILE:tessera> ${CMAKE_SOURCE_DIR}/bench/sphere_640x480.rib)
