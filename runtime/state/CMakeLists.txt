# tessera_runtime: graphics state (here), primitives and split/dice (../geom) and the frame
# loop (../render) in one library; the folders add their sources to it.
add_library(tessera_runtime STATIC GraphicsState.cpp Camera.cpp Motion.cpp Objects.cpp Detail.cpp
                                   SearchPath.cpp Procedural.cpp)
# tessera_ri (the RI C API, shared): DynamicLoad procedurals' Ri* calls reach the state through it.
target_link_libraries(tessera_runtime PUBLIC tessera_rib tessera_ri PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(tessera_runtime PUBLIC ${PROJECT_SOURCE_DIR}
                                                  ${PROJECT_SOURCE_DIR}/ribtools/include
                                                  ${PROJECT_SOURCE_DIR}/kernels/include
                                                  ${PROJECT_SOURCE_DIR}/compiler/include)

add_executable(tessera_state_tests GraphicsStateTest.cpp Issue4StateTest.cpp SearchPathTest.cpp)
target_link_libraries(tessera_state_tests PRIVATE tessera_runtime GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(tessera_state_tests DISCOVERY_TIMEOUT 60)
