# Displays: Exposure, Quantize and image files through OpenImageIO (in a loaded module).

# tessera_oiio (top-level CMakeLists.txt) is the one name for OpenImageIO.

# The OpenImageIO writer is a display module loaded at run time (DisplayModule.h): linking
# OpenImageIO into the executables cost ~0.3 s of dynamic loading (262 libraries) before main().
add_library(tessera_display_oiio MODULE DisplayOiio.cpp)
target_include_directories(tessera_display_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_display_oiio PRIVATE tessera_oiio)
set_target_properties(tessera_display_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The "tiff"/"file" displays (the default) have their own module on libtiff alone
# (DisplayTiff.cpp says why).
find_package(TIFF REQUIRED)
# libdeflate (libtiff's own deflate codec on Debian): the module encodes integer strips on all
# cores with it and hands libtiff raw strips.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
add_library(tessera_display_tiff MODULE DisplayTiff.cpp)
target_include_directories(tessera_display_tiff PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_display_tiff PRIVATE TIFF::TIFF PkgConfig::LIBDEFLATE Threads::Threads)
set_target_properties(tessera_display_tiff PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(tessera_output STATIC Display.cpp)
target_include_directories(tessera_output PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_output PUBLIC tessera_hider Threads::Threads PRIVATE ${CMAKE_DL_LIBS})
# Whatever links the output library finds the module built next to it.
add_dependencies(tessera_output tessera_display_oiio tessera_display_tiff)

# The CLI without a loadable display module: clear error, non-zero exit, nothing written.
add_test(NAME Display.module_missing_cli
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/module_missing_test.sh $<TARGET_FILE:tessera>)
