# The frame loop and the shader library lookup.
target_sources(tessera_runtime PRIVATE Renderer.cpp ShaderLibrary.cpp)
target_link_libraries(tessera_runtime PUBLIC tessera_hider tessera_output tessera_slc)
# Where the build puts the compiled standard shader library (a fallback for binaries run
# from outside build/bin, e.g. tests).
target_compile_definitions(tessera_runtime PRIVATE
  TESSERA_BUILD_SHADER_DIR="${CMAKE_BINARY_DIR}/shaders")

# Host queries (attribute(), option(), rendererinfo(), textureinfo()): a library of its own so
# tessera-shade answers them the same way as the renderer.
add_library(tessera_hostqueries STATIC HostQueries.cpp)
target_include_directories(tessera_hostqueries PUBLIC ${PROJECT_SOURCE_DIR}
                                                      ${PROJECT_SOURCE_DIR}/ribtools/include
                                                      ${PROJECT_SOURCE_DIR}/kernels/include
                                                      ${PROJECT_SOURCE_DIR}/compiler/include)
# textureinfo() reads headers through the OpenImageIO display module (loaded on first use).
target_link_libraries(tessera_hostqueries PUBLIC tessera_slc PRIVATE tessera_output)
target_compile_definitions(tessera_hostqueries PRIVATE
  TESSERA_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(tessera_runtime PUBLIC tessera_hostqueries)

add_executable(tessera_hostqueries_tests HostQueriesTest.cpp)
target_link_libraries(tessera_hostqueries_tests PRIVATE tessera_hostqueries tessera_runtime
                      tessera_oiio GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(tessera_hostqueries_tests DISCOVERY_TIMEOUT 60)
