# Option "searchpath" "display": display modules found on the search path (runtime/output).
add_library(tessera_display_testtext MODULE text_display.cpp)
target_include_directories(tessera_display_testtext PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(tessera_display_testtext PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/displays)

add_executable(tessera_display_searchpath_tests DisplaySearchPathTest.cpp)
target_link_libraries(tessera_display_searchpath_tests PRIVATE tessera_output GTest::gtest_main)
target_compile_definitions(tessera_display_searchpath_tests PRIVATE
  TESSERA_TEST_DISPLAY_DIR="${CMAKE_CURRENT_BINARY_DIR}/displays")
add_dependencies(tessera_display_searchpath_tests tessera_display_testtext)
include(GoogleTest)
gtest_discover_tests(tessera_display_searchpath_tests DISCOVERY_TIMEOUT 60)
