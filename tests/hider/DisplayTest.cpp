// Display tests: write through tessera_output, read back with OpenImageIO, compare with the
// quantization formula applied here.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "runtime/output/Display.h"

namespace tessera::output {
namespace {

namespace fs = std::filesystem;

class DisplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tessera-display-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  // A gradient image: premultiplied colour, alpha ramps, depth increases along x.
  static hider::Image gradient(int w, int h) {
    hider::Image im;
    im.width = w;
    im.height = h;
    im.rgba.resize(size_t(w) * h * 4);
    im.z.resize(size_t(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        size_t p = size_t(y) * w + x;
        float a = float(x) / float(w - 1);
        im.rgba[p * 4 + 0] = a * float(y) / float(h - 1);
        im.rgba[p * 4 + 1] = a * 0.5f;
        im.rgba[p * 4 + 2] = a * 0.25f;
        im.rgba[p * 4 + 3] = a;
        im.z[p] = x == 0 ? INFINITY : 1.0f + float(x);
      }
    return im;
  }
  struct Read {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;  // as stored, converted to float by OIIO (0..1 for integers)
  };
  static Read read(const fs::path& p) {
    Read r;
    auto in = OIIO::ImageInput::open(p.string());
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return r;
    r.spec = in->spec();
    r.pixels.resize(size_t(r.spec.width) * r.spec.height * r.spec.nchannels);
    EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.pixels.data()));
    return r;
  }
  fs::path dir_;
};

TEST_F(DisplayTest, TiffRgba8BitWithoutDitherRoundsToNearest) {
  hider::Image im = gradient(37, 11);
  DisplaySpec spec;
  spec.name = (dir_ / "out.tif").string();
  spec.type = "tiff";
  spec.mode = "rgba";
  spec.colorQuantize = Quantize{255, 0, 255, 0};
  auto res = writeDisplay(im, spec);
  EXPECT_EQ(res.path, spec.name);
  Read r = read(spec.name);
  ASSERT_EQ(r.spec.width, 37);
  ASSERT_EQ(r.spec.height, 11);
  ASSERT_EQ(r.spec.nchannels, 4);
  EXPECT_EQ(r.spec.format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(r.spec.alpha_channel, 3);
  for (size_t i = 0; i < r.pixels.size(); ++i) {
    float expected = std::clamp(std::round(255.0f * im.rgba[i]), 0.0f, 255.0f);
    ASSERT_NEAR(r.pixels[i] * 255.0f, expected, 1e-3) << i;
  }
  // No temporary file left beside it.
  int files = 0;
  for (auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

// Large images are quantized in ranges on several threads (prepare()): every pixel still gets
// its own value, undithered exactly the rounding, dithered within half a step of it.
TEST_F(DisplayTest, LargeImagesQuantizeEveryPixelAcrossThreads) {
  // 280k pixels: several ranges, whose boundaries do not fall on the black first column.
  hider::Image im = gradient(700, 401);
  DisplaySpec spec;
  spec.mode = "rgba";
  spec.colorQuantize = Quantize{255, 0, 255, 0};
  PixelData plain = prepare(im, spec);
  ASSERT_EQ(plain.bits, 8);
  ASSERT_EQ(plain.channels.size(), 4u);
  ASSERT_EQ(plain.bytes.size(), size_t(700) * 401 * 4);
  for (size_t p = 0; p < size_t(700) * 401; ++p)
    for (size_t c = 0; c < 4; ++c)
      ASSERT_EQ(plain.bytes[p * 4 + c],
                uint8_t(std::clamp(std::round(255.0f * im.rgba[p * 4 + c]), 0.0f, 255.0f)))
          << p << " " << c;
  spec.colorQuantize = Quantize{255, 0, 255, 0.5f};
  PixelData dithered = prepare(im, spec);
  PixelData again = prepare(im, spec);
  EXPECT_EQ(dithered.bytes, again.bytes) << "the dither is a function of the pixel";
  EXPECT_NE(dithered.bytes, plain.bytes) << "the dither is applied";
  for (size_t i = 0; i < dithered.bytes.size(); ++i)
    ASSERT_LE(std::abs(float(dithered.bytes[i]) - 255.0f * im.rgba[i]), 1.0f) << i;
}

// The tiff module encodes integer strips itself (predictor and deflate on several threads,
// raw strips to libtiff): an image of several strips reads back exactly, at 8 and 16 bits.
// (Modes of 4, 3 and 1 channels: the predictor has a loop of its own for 3 and 4.)
TEST_F(DisplayTest, TiffIntegerStripsOfSeveralThreadsReadBackExactly) {
  hider::Image im = gradient(301, 203);  // 4 strips of 64 rows, the last one short
  for (const char* mode : {"rgba", "rgb", "a"})
    for (float one : {255.0f, 65535.0f}) {
      SCOPED_TRACE(std::string(mode) + " " + std::to_string(int(one)));
      const int channels = int(std::strlen(mode));
      DisplaySpec spec;
      spec.name = (dir_ / ("strips" + std::to_string(int(one)) + mode + ".tif")).string();
      spec.type = "tiff";
      spec.mode = mode;
      spec.colorQuantize = Quantize{one, 0, one, 0.5f};
      PixelData expected = prepare(im, spec);
      writeDisplay(im, spec);
      Read r = read(spec.name);
      ASSERT_EQ(r.spec.width, 301);
      ASSERT_EQ(r.spec.height, 203);
      ASSERT_EQ(r.spec.nchannels, channels);
      EXPECT_EQ(r.spec.format, one == 255.0f ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
      ASSERT_EQ(r.pixels.size(), size_t(301) * 203 * channels);
      for (size_t i = 0; i < r.pixels.size(); ++i) {
        float want = one == 255.0f ? float(expected.bytes[i]) : expected.values[i];
        ASSERT_EQ(std::lround(r.pixels[i] * one), std::lround(want)) << i;
      }
    }
}

// Empty pixels (RGBA exactly 0) quantize to one value without the dither noise where the noise
// (amplitude d, in [-d, d)) cannot round 0 away from it; elsewhere they get their noise like
// every other pixel.
TEST_F(DisplayTest, EmptyPixelsQuantizeToTheirValueWhateverTheNoise) {
  hider::Image im = gradient(700, 401);  // column 0 is empty; blank every other row too
  for (int y = 0; y < 401; y += 2)
    for (int x = 0; x < 700; ++x)
      for (int c = 0; c < 4; ++c) im.rgba[(size_t(y) * 700 + x) * 4 + c] = 0.0f;
  auto empty = [&](size_t p) {
    const float* c = &im.rgba[p * 4];
    return c[0] == 0.0f && c[1] == 0.0f && c[2] == 0.0f && c[3] == 0.0f;
  };
  struct Case {
    Quantize q;
    Exposure e;
    float value;  // round(d * noise) clamped to [min, max], for every noise in [-1, 1)
  };
  for (const Case& k :
       {Case{{255, 0, 255, 0.5f}, {1, 1}, 0.0f}, Case{{255, -10, 255, 0.45f}, {1, 1}, 0.0f},
        Case{{255, 3, 255, 0.5f}, {1, 1}, 3.0f}, Case{{255, 0, 255, 0.5f}, {2.0f, 2.2f}, 0.0f},
        Case{{65535, 0, 65535, 0.5f}, {1, 1}, 0.0f}}) {
    SCOPED_TRACE(std::to_string(k.q.one) + " " + std::to_string(k.q.min) + " " +
                 std::to_string(k.q.dither));
    DisplaySpec spec;
    spec.mode = "rgba";
    spec.colorQuantize = k.q;
    spec.exposure = k.e;
    PixelData d = prepare(im, spec);
    size_t checked = 0;
    for (size_t p = 0; p < size_t(700) * 401; ++p) {
      if (!empty(p)) continue;
      for (size_t c = 0; c < 4; ++c) {
        float got = d.bits == 8 ? float(d.bytes[p * 4 + c]) : d.values[p * 4 + c];
        ASSERT_EQ(got, k.value) << p << " " << c;
      }
      ++checked;
    }
    EXPECT_GT(checked, size_t(100000));
  }
  // Dither 0.8 can round 0 up to 1: empty pixels are dithered, some to 1, none beyond.
  DisplaySpec spec;
  spec.mode = "rgba";
  spec.colorQuantize = Quantize{255, 0, 255, 0.8f};
  PixelData d = prepare(im, spec);
  size_t ones = 0;
  for (size_t p = 0; p < size_t(700) * 401; ++p) {
    if (!empty(p)) continue;
    for (size_t c = 0; c < 4; ++c) {
      ASSERT_LE(d.bytes[p * 4 + c], 1) << p;
      ones += d.bytes[p * 4 + c] == 1;
    }
  }
  EXPECT_GT(ones, size_t(10000));
}

TEST_F(DisplayTest, PngDefaultDitherStaysWithinHalfAStep) {
  hider::Image im = gradient(64, 16);
  DisplaySpec spec;
  spec.name = (dir_ / "out.png").string();
  spec.type = "png";
  spec.mode = "rgb";
  writeDisplay(im, spec);
  Read r = read(spec.name);
  ASSERT_EQ(r.spec.nchannels, 3);
  EXPECT_EQ(r.spec.format, OIIO::TypeDesc::UINT8);
  int differs = 0;
  for (int p = 0; p < 64 * 16; ++p)
    for (int c = 0; c < 3; ++c) {
      float v = 255.0f * im.rgba[size_t(p) * 4 + c];
      float got = r.pixels[size_t(p) * 3 + c] * 255.0f;
      // round(v + 0.5 * [-1, 1)) is floor or ceil of v: within one step, never further.
      ASSERT_GE(got, std::floor(v - 0.5f) - 1e-3);
      ASSERT_LE(got, std::ceil(v + 0.5f) + 1e-3);
      ASSERT_LE(std::abs(got - v), 1.0f + 1e-3);
      differs += std::abs(got - std::round(v)) > 0.5f;
    }
  EXPECT_GT(differs, 0);  // dither is on by default
}

TEST_F(DisplayTest, ExrRgbazIsFloatWithDepth) {
  hider::Image im = gradient(20, 8);
  im.originX = 5;
  im.originY = 3;
  DisplaySpec spec;
  spec.name = (dir_ / "out.exr").string();
  spec.type = "openexr";
  spec.mode = "rgbaz";
  spec.fullWidth = 40;
  spec.fullHeight = 30;
  writeDisplay(im, spec);
  Read r = read(spec.name);
  ASSERT_EQ(r.spec.nchannels, 5);
  EXPECT_EQ(r.spec.x, 5);
  EXPECT_EQ(r.spec.y, 3);
  EXPECT_EQ(r.spec.full_width, 40);
  EXPECT_EQ(r.spec.full_height, 30);
  std::vector<std::string> names(r.spec.channelnames.begin(), r.spec.channelnames.end());
  std::vector<std::string> want = {"R", "G", "B", "A", "Z"};
  EXPECT_EQ(names, want);
  for (int p = 0; p < 20 * 8; ++p) {
    for (int c = 0; c < 4; ++c) {
      ASSERT_FLOAT_EQ(r.pixels[size_t(p) * 5 + c], im.rgba[size_t(p) * 4 + c]);
    }
    ASSERT_FLOAT_EQ(r.pixels[size_t(p) * 5 + 4], im.z[p]);
  }
}

TEST_F(DisplayTest, ExposureAndSixteenBitQuantize) {
  hider::Image im = gradient(16, 4);
  DisplaySpec spec;
  spec.name = (dir_ / "out16.tif").string();
  spec.mode = "rgb";
  spec.colorQuantize = Quantize{65535, 0, 65535, 0};
  spec.exposure = Exposure{2.0f, 2.2f};
  writeDisplay(im, spec);
  Read r = read(spec.name);
  EXPECT_EQ(r.spec.format, OIIO::TypeDesc::UINT16);
  for (int p = 0; p < 16 * 4; ++p)
    for (int c = 0; c < 3; ++c) {
      double v = std::pow(2.0 * im.rgba[size_t(p) * 4 + c], 1.0 / 2.2);
      double expected = std::clamp(std::round(65535.0 * v), 0.0, 65535.0);
      ASSERT_NEAR(r.pixels[size_t(p) * 3 + c] * 65535.0, expected, 1.01) << p << " " << c;
    }
}

// The frame filters depth only for displays that write it (the renderer asks before hiding).
TEST(DisplayDepth, OnlyModesWithZStoreDepthAndPngDropsItBesideColour) {
  EXPECT_TRUE(displayStoresDepth("file", "rgbz"));
  EXPECT_TRUE(displayStoresDepth("tiff", "Z"));
  EXPECT_TRUE(displayStoresDepth("openexr", "rgbaz"));
  EXPECT_TRUE(displayStoresDepth("mymodule", "z"));  // a module on the display search path
  EXPECT_FALSE(displayStoresDepth("file", "rgba"));
  EXPECT_FALSE(displayStoresDepth("file", "a"));
  EXPECT_FALSE(displayStoresDepth("png", "rgbaz"));   // written as rgba, with a warning
  EXPECT_TRUE(displayStoresDepth("png", "z"));        // an error later, but not for lack of z
  EXPECT_FALSE(displayStoresDepth("file", "zebra"));  // unknown mode: the display reports it
}

TEST_F(DisplayTest, DepthOnlyTiffIsFloat) {
  hider::Image im = gradient(9, 3);
  DisplaySpec spec;
  spec.name = (dir_ / "z.tif").string();
  spec.mode = "z";
  writeDisplay(im, spec);
  Read r = read(spec.name);
  ASSERT_EQ(r.spec.nchannels, 1);
  EXPECT_EQ(r.spec.format, OIIO::TypeDesc::FLOAT);
  for (int p = 0; p < 27; ++p) ASSERT_FLOAT_EQ(r.pixels[p], im.z[p]);
}

TEST_F(DisplayTest, UnwritableDirectoryIsAClearErrorAndLeavesNothing) {
  // Root ignores permission bits, so as root use a directory nobody can create files in.
  fs::path locked = ::geteuid() == 0 ? fs::path("/proc") : dir_ / "locked";
  if (::geteuid() != 0) {
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  }
  DisplaySpec spec;
  spec.name = (locked / "out.tif").string();
  try {
    writeDisplay(gradient(4, 4), spec);
    FAIL() << "expected an OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("not writable"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(locked.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(locked / "out.tif"));
  if (::geteuid() != 0) {
    fs::permissions(locked, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(locked));
  }
}

TEST_F(DisplayTest, FailedRenameRemovesTheTemporaryFile) {
  // The target name is taken by a non-empty directory: the image is written to the
  // temporary file, the rename fails, and nothing is left behind.
  fs::path target = dir_ / "taken.tif";
  fs::create_directories(target / "child");
  DisplaySpec spec;
  spec.name = target.string();
  EXPECT_THROW(writeDisplay(gradient(8, 8), spec), OutputError);
  int files = 0;
  for (auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 0);
  EXPECT_TRUE(fs::is_directory(target / "child"));
}

TEST_F(DisplayTest, FailedWriteKeepsThePreviousImageIntact) {
  // An existing good image must survive a write that fails half-way (here: an image OIIO
  // refuses, 0 channels cannot be opened) -- nothing partial replaces it.
  fs::path target = dir_ / "keep.tif";
  DisplaySpec good;
  good.name = target.string();
  writeDisplay(gradient(8, 8), good);
  auto before = fs::file_size(target);
  DisplaySpec bad = good;
  bad.mode = "rgbx";
  EXPECT_THROW(writeDisplay(gradient(8, 8), bad), OutputError);
  DisplaySpec missing = good;
  missing.name = (dir_ / "no-such-dir" / "x.tif").string();
  EXPECT_THROW(writeDisplay(gradient(8, 8), missing), OutputError);
  EXPECT_EQ(fs::file_size(target), before);
  int files = 0;
  for (auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST_F(DisplayTest, FramebufferWritesATiffAndWarns) {
  DisplaySpec spec;
  spec.name = (dir_ / "render").string();
  spec.type = "framebuffer";
  auto res = writeDisplay(gradient(8, 8), spec);
  EXPECT_EQ(res.path, (dir_ / "render.tif").string());
  ASSERT_FALSE(res.warnings.empty());
  EXPECT_TRUE(fs::exists(res.path));
}

TEST_F(DisplayTest, UnknownTypeNamesTheChoices) {
  DisplaySpec spec;
  spec.name = (dir_ / "x").string();
  spec.type = "jpeg2000";
  try {
    writeDisplay(gradient(4, 4), spec);
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("tiff"), std::string::npos);
  }
}

}  // namespace
}  // namespace tessera::output
