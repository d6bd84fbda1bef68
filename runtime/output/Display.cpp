#include "runtime/output/Display.h"

#include <fcntl.h>
#include <unistd.h>

#include <dlfcn.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <type_traits>

#include "runtime/output/DisplayModule.h"
#include "runtime/util/Parallel.h"

namespace tessera::output {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Deterministic dither noise in [-1, 1) per pixel and channel.
inline float ditherNoise(uint32_t seed, uint32_t pixel, uint32_t channel) {
  uint32_t x = seed * 0x9E3779B1u ^ pixel * 0x85EBCA77u ^ (channel + 1) * 0xC2B2AE3Du;
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return float(x >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

struct Format {
  std::string oiioFormat;  // "tiff", "png", "openexr"
  std::string extension;
  bool framebuffer = false;
};

Format formatOf(const std::string& type) {
  std::string t = lower(type);
  if (t == "tiff" || t == "tif" || t == "file") return {"tiff", ".tif"};
  if (t == "png") return {"png", ".png"};
  if (t == "openexr" || t == "exr") return {"openexr", ".exr"};
  if (t == "framebuffer") return {"tiff", ".tif", true};
  throw OutputError("unknown display type \"" + type +
                    "\" (tiff, file, png, openexr, exr, framebuffer)");
}

// The channels of a display mode; false for a mode Tessera does not know.
bool parseMode(const std::string& spelled, bool* r, bool* a, bool* z) {
  const std::string mode = lower(spelled);
  *r = mode == "rgb" || mode == "rgba" || mode == "rgbz" || mode == "rgbaz";
  *a = mode == "a" || mode == "rgba" || mode == "rgbaz";
  *z = mode == "z" || mode == "rgbz" || mode == "rgbaz";
  return *r || *a || *z;
}

int bitsFor(const Quantize& q) {
  if (q.one == 0) return 32;
  if (q.max <= 255 && q.min >= 0) return 8;
  if (q.max <= 65535 && q.min >= 0) return 16;
  return 32;
}

}  // namespace

std::string displayModulePath(const std::string& type) {
  if (const char* env = std::getenv("TESSERA_DISPLAY_MODULE"); env && *env) return env;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  fs::path dir = ec ? fs::path(".") : exe.parent_path();
  // TIFF (the default display) has a module of its own on libtiff: loading OpenImageIO's
  // libraries costs more than rendering a small frame (DisplayTiff.cpp).
  std::string module =
      formatOf(type).oiioFormat == "tiff" ? "tessera_display_tiff.so" : "tessera_display_oiio.so";
  return (dir / ".." / "lib" / module).lexically_normal().string();
}

namespace {

struct DisplayModule {
  TesseraDisplayWriteFn write = nullptr;
  TesseraImageHeaderFn header = nullptr;  // optional
  std::string error;                      // why it could not be loaded
};

DisplayModule loadDisplayModule(const std::string& path) {
  DisplayModule m;
  // RTLD_LOCAL: OpenImageIO's symbols stay inside the module. Never closed: its libraries'
  // static destructors would run while other threads may still use them.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    m.error = "cannot load display module " + path + ": " + (why ? why : "unknown error");
    return m;
  }
  auto version =
      reinterpret_cast<TesseraDisplayAbiVersionFn>(::dlsym(handle, TESSERA_DISPLAY_ABI_SYMBOL));
  m.write = reinterpret_cast<TesseraDisplayWriteFn>(::dlsym(handle, TESSERA_DISPLAY_WRITE_SYMBOL));
  m.header = reinterpret_cast<TesseraImageHeaderFn>(::dlsym(handle, TESSERA_IMAGE_HEADER_SYMBOL));
  if (!version || !m.write) {
    m.write = nullptr;
    m.error = "display module " + path + " lacks " + TESSERA_DISPLAY_WRITE_SYMBOL + " or " +
              TESSERA_DISPLAY_ABI_SYMBOL;
  } else if (version() != TESSERA_DISPLAY_ABI_VERSION) {
    m.write = nullptr;
    m.error = "display module " + path + " has interface version " + std::to_string(version()) +
              ", expected " + std::to_string(TESSERA_DISPLAY_ABI_VERSION);
  }
  return m;
}

std::mutex moduleMutex;
std::map<std::string, std::shared_future<DisplayModule>> moduleFutures;  // by path

const std::shared_future<DisplayModule>& startModuleLoad(const std::string& path) {
  std::lock_guard<std::mutex> lock(moduleMutex);
  std::shared_future<DisplayModule>& f = moduleFutures[path];
  if (!f.valid()) f = std::async(std::launch::async, loadDisplayModule, path).share();
  return f;
}

TesseraDisplayWriteFn displayWriter(const std::string& type) {
  const DisplayModule& m = startModuleLoad(displayModulePath(type)).get();
  if (!m.write) throw OutputError(m.error);
  return m.write;
}

std::mutex searchPathMutex;
std::vector<std::string> displaySearchDirs;

bool isRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

void setDisplaySearchPath(std::vector<std::string> dirs) {
  std::lock_guard<std::mutex> lock(searchPathMutex);
  displaySearchDirs = std::move(dirs);
}

std::string findDisplayModule(const std::string& type) {
  if (type.empty() || type.find('/') != std::string::npos) return {};
  std::vector<std::string> dirs;
  {
    std::lock_guard<std::mutex> lock(searchPathMutex);
    dirs = displaySearchDirs;
  }
  for (const std::string& d : dirs)
    for (const std::string& name : {"tessera_display_" + type + ".so", type + ".so"})
      if (isRegularFile(fs::path(d) / name)) return (fs::path(d) / name).string();
  return {};
}

bool displayStoresDepth(const std::string& type, const std::string& mode) {
  bool r = false, a = false, z = false;
  if (!parseMode(mode, &r, &a, &z) || !z) return false;
  bool png = false;
  try {
    png = formatOf(type).oiioFormat == "png";
  } catch (const OutputError&) {
    // A type of a display module on the search path: it gets the channels the mode names.
  }
  return !(png && (r || a));  // PNG keeps colour and drops depth (prepare())
}

bool readImageHeader(const std::string& path, ImageHeader* header, std::string* error) {
  const DisplayModule& m = startModuleLoad(displayModulePath("openexr")).get();
  if (!m.write || !m.header) {
    if (error) *error = m.error.empty() ? "the image module cannot read headers" : m.error;
    return false;
  }
  TesseraImageHeader h{};
  char why[1024] = {0};
  if (m.header(path.c_str(), &h, why, sizeof why) != 0) {
    if (error) *error = why[0] ? why : "cannot read the image header";
    return false;
  }
  header->width = h.width;
  header->height = h.height;
  header->channels = h.channels;
  header->textureFormat = h.textureFormat;
  header->hasWorldToCamera = h.hasWorldToCamera != 0;
  header->hasWorldToScreen = h.hasWorldToScreen != 0;
  std::memcpy(header->worldToCamera, h.worldToCamera, sizeof h.worldToCamera);
  std::memcpy(header->worldToScreen, h.worldToScreen, sizeof h.worldToScreen);
  return true;
}

void preloadDisplayModule(const std::string& type) {
  if (std::string found = findDisplayModule(type); !found.empty()) {
    startModuleLoad(found);
    return;
  }
  try {
    startModuleLoad(displayModulePath(type));
  } catch (const OutputError&) {
    // An unknown type: writeDisplay() reports it with the display's name.
  }
}

namespace {
PixelData rgba8Layout(const hider::Image& image, const DisplaySpec& spec);
}  // namespace

PixelData prepare(const hider::Image& image, const DisplaySpec& spec,
                  std::vector<std::string>* warnings) {
  Format format;
  try {
    format = formatOf(spec.type);
  } catch (const OutputError&) {
    if (findDisplayModule(spec.type).empty()) throw;
    format = {lower(spec.type), ""};  // a type of a module on the display search path
  }
  bool r = false, a = false, z = false;
  if (!parseMode(spec.mode, &r, &a, &z))
    throw OutputError("unknown display mode \"" + spec.mode + "\" (rgb, rgba, a, z, rgbz, rgbaz)");
  if (z && format.oiioFormat == "png") {
    if (!r && !a)
      throw OutputError("display \"" + spec.name + "\": PNG cannot store depth; use tiff or exr");
    z = false;
    if (warnings)
      warnings->push_back("display \"" + spec.name +
                          "\": PNG cannot store depth, "
                          "the z channel is not written");
  }
  const bool exr = format.oiioFormat == "openexr";
  Quantize colorQ = spec.colorQuantize.value_or(exr ? Quantize{0, 0, 0, 0} : Quantize{});
  Quantize depthQ = spec.depthQuantize.value_or(Quantize{0, 0, 0, 0});
  if (exr) colorQ = depthQ = Quantize{0, 0, 0, 0};  // OpenEXR holds floats
  bool colour = r || a;
  int bits = colour ? bitsFor(colorQ) : bitsFor(depthQ);
  if (colour && z && bitsFor(colorQ) != bitsFor(depthQ)) {
    // One pixel format per file: mixed sets go all-float, colour un-quantized.
    colorQ = depthQ = Quantize{0, 0, 0, 0};
    bits = 32;
  }
  if (bits == 32 && format.oiioFormat == "png") {
    colorQ = Quantize{65535, 0, 65535, 0.5f};
    bits = 16;
    if (warnings)
      warnings->push_back("display \"" + spec.name +
                          "\": PNG cannot store floats, "
                          "writing 16-bit integers");
  }

  const size_t n = size_t(image.width) * image.height;
  if (z && image.z.size() < n)  // the hider was told no display stores depth
    throw OutputError("display \"" + spec.name + "\": the frame was rendered without depth");
  if (!image.rgba8.empty()) {  // quantized by the frame's filter (bytesQuantize)
    PixelData out = rgba8Layout(image, spec);
    out.bytes.assign(image.rgba8.begin(), image.rgba8.begin() + n * 4);
    return out;
  }
  if ((r || a) && image.rgba.size() < n * 4)
    throw OutputError("display \"" + spec.name + "\": the frame has no colour image");
  PixelData out;
  if (r) out.channels.insert(out.channels.end(), {"R", "G", "B"});
  if (a) out.channels.push_back("A");
  if (z) out.channels.push_back("Z");
  out.bits = bits;
  out.quantized = colour ? colorQ.one != 0 : depthQ.one != 0;
  const size_t nc = out.channels.size();
  const float gain = spec.exposure.gain;
  const float invGamma = spec.exposure.gamma > 0 ? 1.0f / spec.exposure.gamma : 1.0f;
  const bool exposure = gain != 1.0f || invGamma != 1.0f;
  const uint32_t seed = spec.ditherSeed;
  auto quant = [](float v, const Quantize& q, uint32_t seedv, uint32_t pixel, uint32_t ch) {
    if (q.one == 0) return v;
    float x = q.one * v + (q.dither != 0 ? q.dither * ditherNoise(seedv, pixel, ch) : 0.0f);
    return std::clamp(std::round(x), q.min, q.max);
  };
  // Empty pixels (RGBA all zero: most of a frame around a lone object) quantize to one value
  // whatever the dither noise where it cannot round 0 away from it. Exposure keeps 0 at 0
  // (pow(0, 1/gamma)).
  const bool emptyConstant = colorQ.one != 0 && hider::HiderOptions::ByteQuantize::zeroIgnoresNoise(
                                                    colorQ.dither, colorQ.min);
  const float emptyValue = std::clamp(0.0f, colorQ.min, colorQ.max);
  // One pass over pixels (not samples): exposure, then quantize, per channel, straight into
  // the file's type for 8 bits (a float copy of a 1080p image is 33 MB of fresh memory).
  auto fillRange = [&](auto* dst, size_t p0, size_t p1) {
    using T = std::remove_pointer_t<decltype(dst)>;
    const size_t colourChannels = (r ? 3 : 0) + (a ? 1 : 0);
    for (size_t p = p0; p < p1; ++p) {
      T* o = dst + p * nc;
      const float* c = &image.rgba[p * 4];
      uint32_t pid = uint32_t(p);
      size_t k = 0;
      if (emptyConstant && c[0] == 0.0f && c[1] == 0.0f && c[2] == 0.0f && c[3] == 0.0f) {
        for (; k < colourChannels; ++k) o[k] = T(emptyValue);
      } else if (r) {
        for (int i = 0; i < 3; ++i) {
          float v = c[i];
          if (exposure) v = std::pow(std::max(0.0f, gain * v), invGamma);
          o[k] = T(quant(v, colorQ, seed, pid, uint32_t(i)));
          ++k;
        }
        if (a) o[k++] = T(quant(c[3], colorQ, seed, pid, 3));
      } else if (a) {
        o[k++] = T(quant(c[3], colorQ, seed, pid, 3));
      }
      if (z) {
        float d = image.z[p];
        o[k++] =
            T(depthQ.one == 0 ? d : quant(std::isinf(d) ? depthQ.max : d, depthQ, seed, pid, 4));
      }
    }
  };
  // Pixels are independent (the dither noise is a hash of the pixel index): large images are
  // cut into ranges on the machine's cores (a 1080p frame: 40-75 ms on one core).
  auto fill = [&](auto* dst) {
    const size_t chunks = hostWorkers(n / 65536);
    forEachPart(chunks, [&](size_t c) { fillRange(dst, n * c / chunks, n * (c + 1) / chunks); });
  };
  if (bits == 8) {
    out.bytes.resize(n * nc);
    fill(out.bytes.data());
  } else {
    out.values.resize(n * nc);
    fill(out.values.data());
  }
  return out;
}

namespace {
// The channels of a frame quantized by its filter (Image::rgba8), without the bytes; throws
// unless they are the bytes `spec` would write (quantized for this display, whole).
PixelData rgba8Layout(const hider::Image& image, const DisplaySpec& spec) {
  const std::optional<Quantize> q = bytesQuantize(spec);
  const hider::HiderOptions::ByteQuantize& iq = image.rgba8Quantize;
  if (!(q && q->one == iq.one && q->min == iq.min && q->max == iq.max && q->dither == iq.dither &&
        spec.ditherSeed == iq.ditherSeed &&
        image.rgba8.size() >= size_t(image.width) * image.height * 4))
    throw OutputError("display \"" + spec.name +
                      "\": the frame was quantized to 8-bit RGBA for another display");
  PixelData out;
  out.channels = {"R", "G", "B", "A"};
  out.bits = 8;
  out.quantized = true;
  return out;
}
}  // namespace

std::optional<Quantize> bytesQuantize(const DisplaySpec& spec) {
  bool r = false, a = false, z = false;
  if (!parseMode(spec.mode, &r, &a, &z) || !r || !a || z) return std::nullopt;
  Format format;
  try {
    format = formatOf(spec.type);
  } catch (const OutputError&) {
    return std::nullopt;
  }
  if (format.oiioFormat == "openexr") return std::nullopt;  // floats
  if (spec.exposure.gain != 1.0f || spec.exposure.gamma != 1.0f) return std::nullopt;
  const Quantize q = spec.colorQuantize.value_or(Quantize{});
  if (bitsFor(q) != 8) return std::nullopt;
  return q;
}

DisplayResult writeDisplay(const hider::Image& image, const DisplaySpec& spec) {
  DisplayResult result;
  // A module of the type on the display search path comes first; a type only it knows keeps
  // the file name as given.
  TesseraDisplayWriteFn searchPathWriter = nullptr;
  std::string moduleProblem;
  if (std::string found = findDisplayModule(spec.type); !found.empty()) {
    const DisplayModule& m = startModuleLoad(found).get();
    searchPathWriter = m.write;
    moduleProblem = m.error;
  }
  Format format;
  try {
    format = formatOf(spec.type);
  } catch (const OutputError& e) {
    if (!searchPathWriter)
      throw OutputError(moduleProblem.empty() ? std::string(e.what())
                                              : moduleProblem + "; " + e.what());
    format = {lower(spec.type), ""};
  }
  if (!moduleProblem.empty())
    result.warnings.push_back(moduleProblem + " (display search path); using the built-in " +
                              format.oiioFormat + " writer");
  if (spec.name.empty()) throw OutputError("display without a file name");
  fs::path path(spec.name);
  if (format.framebuffer) {
    if (!path.has_extension()) path += format.extension;
    result.warnings.push_back("framebuffer display \"" + spec.name +
                              "\": no window system here, wrote " + path.string());
  }
  // A frame quantized by its filter (bytesQuantize): its bytes are the file's pixels.
  const bool quantizedFrame = !image.rgba8.empty();
  PixelData data =
      quantizedFrame ? rgba8Layout(image, spec) : prepare(image, spec, &result.warnings);
  if (image.width <= 0 || image.height <= 0)
    throw OutputError("display \"" + spec.name + "\": empty image");

  fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw OutputError("cannot write image \"" + path.string() + "\": directory \"" + dir.string() +
                      "\" does not exist");
  // The writer module (loaded in the background since start-up, or now): a missing module is
  // an error before anything is created.
  TesseraDisplayWriteFn writeImage = searchPathWriter ? searchPathWriter : displayWriter(spec.type);
  // Temporary file in the same directory (rename is atomic within a file system); its
  // extension is the real one so OpenImageIO's writers are happy with it. Creating it is
  // also the writability check (access() says yes to root even where creation fails).
  fs::path tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()) +
                        format.extension);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0 || ::access(dir.c_str(), W_OK) != 0) {
    int err = errno;
    if (fd >= 0) {
      ::close(fd);
      fs::remove(tmp, ec);
    }
    throw OutputError("cannot write image \"" + path.string() + "\": directory \"" + dir.string() +
                      "\" is not writable (" + std::strerror(err) + ")");
  }
  ::close(fd);
  auto fail = [&](const std::string& why) {
    fs::remove(tmp, ec);
    throw OutputError("cannot write image \"" + path.string() + "\": " + why);
  };

  std::vector<const char*> names;
  for (const std::string& c : data.channels) names.push_back(c.c_str());
  // Quantized values are integers already: hand them over in the file's own type, so the
  // writer does no scaling or rounding of its own.
  vk::HostVector<uint16_t> u16;
  const void* pixels = data.values.data();
  if (quantizedFrame) {
    pixels = image.rgba8.data();
  } else if (data.bits == 8) {
    pixels = data.bytes.data();
  } else if (data.bits == 16) {
    u16.assign(data.values.begin(), data.values.end());
    pixels = u16.data();
  }
  std::string tmpName = tmp.string();
  TesseraDisplayImage di{};
  di.path = tmpName.c_str();
  di.format = format.oiioFormat.c_str();
  di.width = image.width;
  di.height = image.height;
  di.originX = image.originX;
  di.originY = image.originY;
  di.fullWidth = spec.fullWidth > 0 ? spec.fullWidth : image.width;
  di.fullHeight = spec.fullHeight > 0 ? spec.fullHeight : image.height;
  di.channelCount = int(names.size());
  di.channelNames = names.data();
  di.bits = data.bits;
  di.pixels = pixels;
  di.compression = format.oiioFormat == "openexr" ? "zip" : nullptr;
  char error[1024] = {0};
  if (writeImage(&di, error, sizeof error) != 0)
    fail(error[0] ? error : "the display module failed");
  fs::rename(tmp, path, ec);
  if (ec) fail("rename failed: " + ec.message());
  result.path = path.string();
  return result;
}

}  // namespace tessera::output
