// tessera_display_tiff.so: the display module of the "tiff" / "file" display types, written
// with libtiff directly (as PRMan's and Aqsis's tiff drivers are). OpenImageIO writes every
// other format (tessera_display_oiio.so), but Debian's OpenImageIO links 261 shared
// libraries, and loading them costs 0.5-1.2 s of CPU per render on a 2-core machine, more
// than a whole 640x480 frame; libtiff brings a dozen. The files are what OpenImageIO's TIFF
// writer makes: contiguous samples, RGB (or min-is-black) plus extra samples with associated
// (premultiplied) alpha, data window origin in XPOSITION/YPOSITION with unit resolution, full
// size in the PIXAR_IMAGEFULL* tags, deflate with a predictor.
#include <libdeflate.h>
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "runtime/output/DisplayModule.h"
#include "runtime/util/Parallel.h"

namespace {

// libtiff reports through process-wide handlers: the last message of this thread's write.
thread_local std::string lastTiffError;

void onTiffError(const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  lastTiffError = std::string(module ? module : "libtiff") + ": " + buf;
}

// The deflate level of the strips (libdeflate): level 2 is the fastest here on rendered frames
// (the 1080p bench sphere, 92% zero bytes after the predictor: 20.7 ms on one core against
// 24.5 at level 1 and 24.2 at level 4, for 3% more bytes than level 4 and 7% more than level
// 6, which takes 42 ms).
constexpr int kDeflateLevel = 2;

// Integer strips (8 and 16 bits) are encoded here on all cores and written raw, byte for byte
// what libtiff's own codec would store: each row horizontally differenced per channel
// (TIFF predictor 2, in the machine's byte order, which is the file's), then one zlib stream
// (COMPRESSION_ADOBE_DEFLATE). libtiff encodes strips one after the other on one core: 40-50
// ms of a 1080p frame's display.
// The difference of a row is written beside its source (no copy of the strip, and a loop the
// compiler vectorises: an in-place backward loop is neither), with the channel count a
// constant of the loop for the common counts.
template <class T, int C>
void differenceRow(const T* src, T* dst, size_t rowSamples, int channels) {
  const size_t c = C > 0 ? size_t(C) : size_t(channels);
  for (size_t i = 0; i < c && i < rowSamples; ++i) dst[i] = src[i];
  for (size_t i = c; i < rowSamples; ++i) dst[i] = T(src[i] - src[i - c]);
}
template <class T>
void differenceRows(const unsigned char* src, unsigned char* dst, uint32_t rows, size_t rowSamples,
                    int channels) {
  for (uint32_t r = 0; r < rows; ++r) {
    const T* s = reinterpret_cast<const T*>(src) + r * rowSamples;
    T* d = reinterpret_cast<T*>(dst) + r * rowSamples;
    switch (channels) {
      case 3:
        differenceRow<T, 3>(s, d, rowSamples, channels);
        break;
      case 4:
        differenceRow<T, 4>(s, d, rowSamples, channels);
        break;
      default:
        differenceRow<T, 0>(s, d, rowSamples, channels);
    }
  }
}

bool writeIntegerStrips(TIFF* tif, const unsigned char* src, size_t rowBytes, uint32_t height,
                        uint32_t rowsPerStrip, int channels, int bits) {
  const uint32_t strips = (height + rowsPerStrip - 1) / rowsPerStrip;
  std::vector<std::vector<unsigned char>> encoded(strips);
  std::vector<char> failed(strips, 0);
  auto encode = [&](uint32_t first, uint32_t step) {
    libdeflate_compressor* c = libdeflate_alloc_compressor(kDeflateLevel);
    if (!c) {
      for (uint32_t s = first; s < strips; s += step) failed[s] = 1;
      return;
    }
    // Scratch reused strip after strip; each strip keeps only its compressed bytes (a
    // worst-case-sized buffer per strip was 8 MB of fresh pages at 1080p).
    const size_t stripBytes = size_t(std::min(rowsPerStrip, height)) * rowBytes;
    std::vector<unsigned char> rows(stripBytes);
    std::vector<unsigned char> out(libdeflate_zlib_compress_bound(c, stripBytes));
    for (uint32_t s = first; s < strips; s += step) {
      const uint32_t y = s * rowsPerStrip, h = std::min(rowsPerStrip, height - y);
      const size_t rowSamples = rowBytes / size_t(bits / 8);
      if (bits == 8)
        differenceRows<uint8_t>(src + y * rowBytes, rows.data(), h, rowSamples, channels);
      else
        differenceRows<uint16_t>(src + y * rowBytes, rows.data(), h, rowSamples, channels);
      size_t n =
          libdeflate_zlib_compress(c, rows.data(), size_t(h) * rowBytes, out.data(), out.size());
      encoded[s].assign(out.begin(), out.begin() + std::ptrdiff_t(n));
      failed[s] = n == 0;
    }
    libdeflate_free_compressor(c);
  };
  const uint32_t threads = uint32_t(tessera::hostWorkers(strips));
  tessera::forEachPart(threads, [&](size_t t) { encode(uint32_t(t), threads); });
  for (uint32_t s = 0; s < strips; ++s) {
    if (failed[s]) {
      lastTiffError = "deflate failed on strip " + std::to_string(s);
      return false;
    }
    if (TIFFWriteRawStrip(tif, s, encoded[s].data(), tmsize_t(encoded[s].size())) < 0) return false;
  }
  return true;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int tessera_display_abi_version(void) {
  return TESSERA_DISPLAY_ABI_VERSION;
}

extern "C" __attribute__((visibility("default"))) int tessera_display_write(
    const TesseraDisplayImage* image, char* error, size_t errorSize) {
  if (std::strcmp(image->format, "tiff") != 0)
    return tesseraDisplayFail(std::string("the tiff display module cannot write ") + image->format,
                              error, errorSize);
  const int n = image->channelCount, bits = image->bits;
  if (n < 1 || image->width < 1 || image->height < 1 || !(bits == 8 || bits == 16 || bits == 32))
    return tesseraDisplayFail("tiff: bad image description", error, errorSize);
  TIFFSetErrorHandler(onTiffError);
  TIFFSetWarningHandler(nullptr);  // unknown-tag chatter is not the user's business
  lastTiffError.clear();
  TIFF* tif = TIFFOpen(image->path, "w");
  if (!tif)
    return tesseraDisplayFail(
        "tiff: cannot create " + std::string(image->path) + ": " + lastTiffError, error, errorSize);

  // Colour channels first (the Display code orders them R, G, B, A, Z).
  auto name = [&](int i) { return std::string(image->channelNames[i]); };
  const bool rgb = n >= 3 && name(0) == "R" && name(1) == "G" && name(2) == "B";
  const int base = rgb ? 3 : 1;
  std::vector<uint16_t> extra;
  for (int i = base; i < n; ++i)
    extra.push_back(name(i) == "A" ? EXTRASAMPLE_ASSOCALPHA : EXTRASAMPLE_UNSPECIFIED);

  const uint32_t rows = uint32_t(std::max(1, std::min(image->height, 64)));
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, uint32_t(image->width));
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, uint32_t(image->height));
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, uint16_t(n));
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, uint16_t(bits));
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, bits == 32 ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, rgb ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT);
  if (!extra.empty()) TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, uint16_t(extra.size()), extra.data());
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, rows);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
  TIFFSetField(tif, TIFFTAG_PREDICTOR, bits == 32 ? PREDICTOR_FLOATINGPOINT : PREDICTOR_HORIZONTAL);
  TIFFSetField(tif, TIFFTAG_ZIPQUALITY, kDeflateLevel);
  TIFFSetField(tif, TIFFTAG_SOFTWARE, "Tessera");
  // Data window within the full image (crop windows), as OpenImageIO writes and reads it.
  TIFFSetField(tif, TIFFTAG_RESOLUTIONUNIT, RESUNIT_NONE);
  TIFFSetField(tif, TIFFTAG_XRESOLUTION, 1.0f);
  TIFFSetField(tif, TIFFTAG_YRESOLUTION, 1.0f);
  if (image->originX || image->originY) {
    TIFFSetField(tif, TIFFTAG_XPOSITION, float(image->originX));
    TIFFSetField(tif, TIFFTAG_YPOSITION, float(image->originY));
  }
  if (image->fullWidth != image->width || image->fullHeight != image->height || image->originX ||
      image->originY) {
    TIFFSetField(tif, TIFFTAG_PIXAR_IMAGEFULLWIDTH, uint32_t(image->fullWidth));
    TIFFSetField(tif, TIFFTAG_PIXAR_IMAGEFULLLENGTH, uint32_t(image->fullHeight));
  }

  const size_t rowBytes = size_t(image->width) * size_t(n) * size_t(bits / 8);
  const auto* src = static_cast<const unsigned char*>(image->pixels);
  bool ok = true;
  if (bits != 32) {
    ok = writeIntegerStrips(tif, src, rowBytes, uint32_t(image->height), rows, n, bits);
  } else {
    // Floats go through libtiff's codec (its floating-point predictor), which works in place
    // on the strip buffer: strips are written from a copy.
    std::vector<unsigned char> strip;
    for (uint32_t y = 0, s = 0; ok && y < uint32_t(image->height); y += rows, ++s) {
      uint32_t h = std::min<uint32_t>(rows, uint32_t(image->height) - y);
      strip.assign(src + y * rowBytes, src + (y + h) * rowBytes);
      ok = TIFFWriteEncodedStrip(tif, s, strip.data(), tmsize_t(strip.size())) >= 0;
    }
  }
  if (ok) ok = TIFFFlush(tif) == 1;
  TIFFClose(tif);
  if (!ok)
    return tesseraDisplayFail(
        "tiff: writing " + std::string(image->path) + " failed: " + lastTiffError, error,
        errorSize);
  return 0;
}
