// The C interface between the renderer and a display module (a shared library loaded at run
// time, as RenderMan display drivers are). The OpenImageIO writer lives in such a module,
// tessera_display_oiio.so next to the executable (../lib), so that the renderer's executable
// does not pull OpenImageIO's few hundred shared libraries through the dynamic loader at
// start-up; the module is loaded on a background thread while the scene is parsed and shaded.
#pragma once

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TESSERA_DISPLAY_ABI_VERSION 1

// One image to write: width*height pixels of `channelCount` interleaved channels, each of
// `bits` bits (8, 16: unsigned integers; 32: float).
typedef struct TesseraDisplayImage {
  const char* path;    // file to create (the caller renames it into place)
  const char* format;  // OpenImageIO format name: "tiff", "png", "openexr"
  int width, height;
  int originX, originY;       // data window origin (crop windows)
  int fullWidth, fullHeight;  // full image size
  int channelCount;
  const char* const* channelNames;  // "R", "G", "B", "A", "Z"
  int bits;
  const void* pixels;
  const char* compression;  // null: the format's default
} TesseraDisplayImage;

// Returns 0 on success; otherwise writes a message (NUL-terminated, at most errorSize bytes)
// to `error` and returns non-zero.
typedef int (*TesseraDisplayWriteFn)(const TesseraDisplayImage* image, char* error,
                                     size_t errorSize);
typedef int (*TesseraDisplayAbiVersionFn)(void);

// Optional: the header of an image file (textureinfo()), from modules that read images.
typedef struct TesseraImageHeader {
  int width, height, channels;
  char textureFormat[64];  // maketx's "textureformat" ("Plain Texture", "Shadow", ...) or ""
  int hasWorldToCamera, hasWorldToScreen;
  float worldToCamera[16], worldToScreen[16];  // as stored (row-major, row vectors)
} TesseraImageHeader;
typedef int (*TesseraImageHeaderFn)(const char* path, TesseraImageHeader* header, char* error,
                                    size_t errorSize);

#define TESSERA_DISPLAY_WRITE_SYMBOL "tessera_display_write"
#define TESSERA_IMAGE_HEADER_SYMBOL "tessera_image_header"
#define TESSERA_DISPLAY_ABI_SYMBOL "tessera_display_abi_version"

#ifdef __cplusplus
}
#endif

#ifdef __cplusplus
#include <cstdio>
#include <string>
// For C++ modules: writes `why` to the caller's error buffer and returns the failure status.
inline int tesseraDisplayFail(const std::string& why, char* error, size_t errorSize) {
  if (error && errorSize) std::snprintf(error, errorSize, "%s", why.c_str());
  return 1;
}
#endif
