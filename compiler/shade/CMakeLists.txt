# tessera-shade: shades a grid of points through a compiled shader (like OSL's testshade);
# the library tessera_shade is how compiler tests run shaders without the renderer.
# (tessera_vk and tessera_vk_testing are defined later, in runtime/vk: linked by name.)

add_library(tessera_shade STATIC Shade.cpp)
target_include_directories(tessera_shade PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_shade PUBLIC tessera_slc tessera_vk PRIVATE tessera_oiio
                      tessera_hostqueries)

add_executable(tessera-shade main.cpp)
target_link_libraries(tessera-shade PRIVATE tessera_shade)

add_executable(tessera_shade_tests ShadeTest.cpp)
target_link_libraries(tessera_shade_tests PRIVATE tessera_shade tessera_vk_testing tessera_oiio
                      GTest::gtest_main)
set(seed_shaders ${PROJECT_SOURCE_DIR}/../shared/seed/shaders)
if(IS_DIRECTORY ${seed_shaders})
  target_compile_definitions(tessera_shade_tests PRIVATE TESSERA_SEED_SHADERS="${seed_shaders}")
endif()
include(GoogleTest)
gtest_discover_tests(tessera_shade_tests DISCOVERY_TIMEOUT 120
                     PROPERTIES ENVIRONMENT "TESSERA_VALIDATION=1")
