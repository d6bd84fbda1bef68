# tessera_rib: RIB reading (ASCII, gzip, binary), declarations, request table, RIB writing;
# ribtool; the RI C API (libtessera_ri.so).
add_library(tessera_rib STATIC
  src/Request.cpp
  src/Declarations.cpp
  src/RequestTable.cpp
  src/ByteSource.cpp
  src/Lexer.cpp
  src/Reader.cpp
  src/ByteSink.cpp
  src/Writer.cpp
  src/PrimVars.cpp
  src/Edit.cpp
  src/Tools.cpp
  src/SearchPath.cpp
)
target_include_directories(tessera_rib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tessera_rib PRIVATE ZLIB::ZLIB)

add_executable(ribtool tool/ribtool.cpp)
target_link_libraries(ribtool PRIVATE tessera_rib)

add_executable(tessera_rib_tests
  tests/ReaderTest.cpp
  tests/DeclarationsTest.cpp
  tests/EncodingTest.cpp
  tests/PrimVarsTest.cpp
  tests/ToolsTest.cpp
)
target_link_libraries(tessera_rib_tests PRIVATE tessera_rib GTest::gtest_main ZLIB::ZLIB)
target_compile_definitions(tessera_rib_tests PRIVATE RIB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
include(GoogleTest)
gtest_discover_tests(tessera_rib_tests DISCOVERY_TIMEOUT 30)

# The RI C API as a shared library with a stable C ABI (only the Ri* symbols and
# tessera::rib::setRenderHandler* are exported) and a pkg-config file.
add_library(tessera_ri SHARED ri/src/Ri.cpp)
target_include_directories(tessera_ri PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ri/include
                                             ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tessera_ri PRIVATE tessera_rib)
target_link_options(tessera_ri PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(tessera_ri PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON VERSION ${PROJECT_VERSION} SOVERSION 0)
include(GNUInstallDirs)
set(PC_PREFIX ${CMAKE_INSTALL_PREFIX})
set(PC_LIBDIR ${CMAKE_INSTALL_FULL_LIBDIR})
set(PC_INCLUDEDIR ${CMAKE_INSTALL_FULL_INCLUDEDIR}/tessera)
configure_file(ri/tessera-ri.pc.in ${CMAKE_CURRENT_BINARY_DIR}/tessera-ri.pc @ONLY)
# pkg-config prefers "-uninstalled" files: this one points into the build tree.
set(PC_PREFIX ${CMAKE_BINARY_DIR})
set(PC_LIBDIR ${CMAKE_LIBRARY_OUTPUT_DIRECTORY})
set(PC_INCLUDEDIR ${CMAKE_CURRENT_SOURCE_DIR}/ri/include)
configure_file(ri/tessera-ri.pc.in ${CMAKE_BINARY_DIR}/lib/pkgconfig/tessera-ri-uninstalled.pc @ONLY)
install(TARGETS tessera_ri ribtool)
install(FILES ri/include/ri.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tessera)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tessera-ri.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

add_executable(tessera_ri_tests tests/RiApiTest.cpp)
target_link_libraries(tessera_ri_tests PRIVATE tessera_ri tessera_rib GTest::gtest_main)
gtest_discover_tests(tessera_ri_tests DISCOVERY_TIMEOUT 30)

# A plain C program using ri.h, as a client would.
add_executable(ri_c_client tests/ri_c_client.c)
target_link_libraries(ri_c_client PRIVATE tessera_ri)

# libFuzzer target for the reader (clang only): cmake -DCMAKE_CXX_COMPILER=clang++
# -DTESSERA_RIB_FUZZ=ON; run with bench/rib_fuzz.sh.
option(TESSERA_RIB_FUZZ "Build the libFuzzer target rib_reader_fuzz (needs clang)" OFF)
if(TESSERA_RIB_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  get_target_property(rib_sources tessera_rib SOURCES)
  add_executable(rib_reader_fuzz fuzz/ReaderFuzz.cpp ${rib_sources})
  target_include_directories(rib_reader_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(rib_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(rib_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(rib_reader_fuzz PRIVATE ZLIB::ZLIB)
elseif(TESSERA_RIB_FUZZ)
  message(WARNING "TESSERA_RIB_FUZZ needs clang; rib_reader_fuzz not built")
endif()
