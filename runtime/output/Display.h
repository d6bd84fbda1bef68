// Displays: writes the hider's filtered pixels to image files through libtiff or OpenImageIO (in
// run-time loaded modules, see below), after
// RenderMan's Exposure and Quantize. Headless: a "framebuffer" display writes a file too.
//
//   Display types: "tiff", "file" (= tiff), "png", "openexr" / "exr", "framebuffer"
//   (a TIFF named after the display, with a warning).
//   Modes: "rgb", "rgba", "a", "z", "rgbz", "rgbaz".
//   Pixel pipeline (RISpec order): colour = (gain * colour) ^ (1 / gamma) on R, G, B; then
//   each channel v -> round(one * v + dither * r), r uniform in [-1, 1) per pixel and channel
//   (deterministic), clamped to [min, max]; one == 0 means "store floats".
//   Defaults: colour and alpha 8-bit (one 255, 0..255, dither 0.5) for tiff/png, floats for
//   exr; depth always floats unless a "z" Quantize says otherwise. Channel sets that mix
//   quantized colour and float depth are written all-float in TIFF; PNG cannot store depth,
//   so its "z" channels are dropped with a warning.
//   Files are written to a temporary name in the target directory and renamed into place,
//   so a failed render never leaves a truncated image behind.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/hider/Hider.h"

namespace tessera::output {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Quantize {  // RiQuantize
  float one = 255, min = 0, max = 255, dither = 0.5f;
};

struct Exposure {  // RiExposure
  float gain = 1, gamma = 1;
};

struct DisplaySpec {
  std::string name;           // file name
  std::string type = "tiff";  // see above
  std::string mode = "rgba";
  std::optional<Quantize> colorQuantize;  // absent: the type's default (see above)
  std::optional<Quantize> depthQuantize;  // absent: floats
  Exposure exposure;
  int fullWidth = 0, fullHeight = 0;  // full image size for crop windows (0: the image's)
  uint32_t ditherSeed = 0;
};

struct DisplayResult {
  std::string path;                   // file written
  std::vector<std::string> warnings;  // for the user (framebuffer, dropped channels, ...)
};

// Writes `image` as `spec` says (an image of rgba8 bytes only for a display bytesQuantize()
// accepts, with the bytes quantized as it says). Throws OutputError with a clear message (unknown
// type or mode, directory not writable, OpenImageIO failure); no partial file is left behind.
DisplayResult writeDisplay(const hider::Image& image, const DisplaySpec& spec);

// The quantization of a display that stores exactly 8-bit R, G, B, A from colour without an
// exposure change (mode "rgba", a tiff/png/framebuffer type, colour Quantize of 8 bits or the
// default): the frame's filter can then produce its bytes itself (hider::HiderOptions::
// quantizeBytes with spec.ditherSeed), and writeDisplay() writes an Image's rgba8 as they are.
// nullopt for every other display (or an unknown type or mode).
std::optional<Quantize> bytesQuantize(const DisplaySpec& spec);

// Whether a display of this type and mode writes a depth channel (modes z, rgbz, rgbaz; PNG
// drops it beside colour), so the frame must filter depth (hider::HiderOptions::depth).
bool displayStoresDepth(const std::string& type, const std::string& mode);

// Image writers are plug-ins (DisplayModule.h) in ../lib/ next to the executable:
// tessera_display_tiff.so (libtiff) for the "tiff", "file" and "framebuffer" types,
// tessera_display_oiio.so (OpenImageIO) for the others; $TESSERA_DISPLAY_MODULE replaces both.
// displayModulePath(type) says which. preloadDisplayModule(type) starts loading a type's module
// on a background thread (idempotent); writeDisplay() waits for it (or loads it itself) and
// throws OutputError naming the path and dlerror() when it cannot be loaded. (Loading
// OpenImageIO's libraries in the background holds the dynamic loader's lock, which stalls
// lavapipe's threads: preload only where the load would otherwise follow the render.)
void preloadDisplayModule(const std::string& type);

// The header of an image file, read through the OpenImageIO module (loaded on first use).
// Returns false and sets *error when the module or the file cannot be read.
struct ImageHeader {
  int width = 0, height = 0, channels = 0;
  std::string textureFormat;  // maketx's "textureformat", or ""
  bool hasWorldToCamera = false, hasWorldToScreen = false;
  float worldToCamera[16] = {}, worldToScreen[16] = {};
};
bool readImageHeader(const std::string& path, ImageHeader* header, std::string* error);
std::string displayModulePath(const std::string& type);

// Option "searchpath" "display" (as directories): before the built-in writers, writeDisplay()
// looks there for a module of the display type, "tessera_display_<type>.so" or "<type>.so"
// (the DisplayModule.h interface; PRMan looks for d_<type>.so the same way). A type only such a
// module knows is written with the name as given and `format` = the type. A module that is
// found but cannot be loaded is reported as a warning and the built-in writer is used, when
// the type has one. Process-wide; the CLI sets it from each world's options.
void setDisplaySearchPath(std::vector<std::string> dirs);
// The module for `type` on the display search path; "" when there is none.
std::string findDisplayModule(const std::string& type);

// The channel values that would be written (tests, imagers): width*height*channels values,
// as bytes for 8-bit files (bytes), else as floats (values; quantized values as floats).
struct PixelData {
  std::vector<std::string> channels;  // "R", "G", "B", "A", "Z"
  vk::HostArray<float> values;        // bits 16 and 32 (prepare() writes every element)
  vk::HostArray<uint8_t> bytes;       // bits 8: what the file holds, no float copy
  bool quantized = false;             // colour/alpha channels hold integers
  int bits = 32;                      // 8, 16 or 32 (float)
};
PixelData prepare(const hider::Image& image, const DisplaySpec& spec,
                  std::vector<std::string>* warnings = nullptr);

}  // namespace tessera::output
