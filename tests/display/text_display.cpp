// tessera_display_testtext.so: a display module for the tests of Option "searchpath"
// "display" (DisplayModule.h interface). It writes a text file: a header line
// "tessera-test-display FORMAT WIDTH HEIGHT BITS CHANNEL..." and then one line per pixel with
// its channel values, so a test can check what reached the module.
#include <cstdint>
#include <cstdio>

#include "runtime/output/DisplayModule.h"

extern "C" __attribute__((visibility("default"))) int tessera_display_abi_version(void) {
  return TESSERA_DISPLAY_ABI_VERSION;
}

extern "C" __attribute__((visibility("default"))) int tessera_display_write(
    const TesseraDisplayImage* image, char* error, size_t errorSize) {
  std::FILE* f = std::fopen(image->path, "w");
  if (!f) {
    std::snprintf(error, errorSize, "cannot create %s", image->path);
    return 1;
  }
  std::fprintf(f, "tessera-test-display %s %d %d %d", image->format, image->width, image->height,
               image->bits);
  for (int c = 0; c < image->channelCount; ++c) std::fprintf(f, " %s", image->channelNames[c]);
  std::fprintf(f, "\n");
  const size_t n = size_t(image->width) * size_t(image->height) * size_t(image->channelCount);
  for (size_t k = 0; k < n; ++k) {
    double v = image->bits == 8    ? double(static_cast<const uint8_t*>(image->pixels)[k])
               : image->bits == 16 ? double(static_cast<const uint16_t*>(image->pixels)[k])
                                   : double(static_cast<const float*>(image->pixels)[k]);
    std::fprintf(f, "%g%c", v, (k + 1) % size_t(image->channelCount) == 0 ? '\n' : ' ');
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
