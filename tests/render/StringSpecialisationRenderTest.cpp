// Instance specialisation through the renderer: primitives whose shader instances differ only
// in a string parameter that a string operation reads get their own shading groups (kernels
// with the value folded), and so do light instances of one light shader. Also: the dicer
// writes the globals that any of a frame's groups reads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "runtime/render/Renderer.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/rib/Reader.h"

namespace tessera {
namespace {

using vk::testing::GpuTest;

struct Rendered {
  hider::Image image;
  render::FrameStats stats;
  std::string printed;  // shader printf() output
  float at(int x, int y, int c) const { return image.rgba[size_t(y * image.width + x) * 4 + c]; }
};

class StringRender : public GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    // One folder per process: ctest runs this binary's tests side by side, and TearDown
    // removes the folder (a shared one lost its shaders to the other test's TearDown).
    dir_ = std::filesystem::temp_directory_path() /
           ("tessera_string_render_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    GpuTest::TearDown();
  }
  void writeShader(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / (name + ".sl")) << text;
  }
  Rendered render(const std::string& rib) {
    Rendered out;
    render::RenderOptions ro;
    ro.writeDisplays = false;
    ro.standardShaderDirs = {TESSERA_TEST_SHADER_DIR};
    ro.shaderDirs = {dir_.string()};
    ro.printfOutput = [&](const std::string& text) { out.printed += text; };
    auto sink = [&](const rib::Diagnostic& d) { ADD_FAILURE() << rib::formatDiagnostic(d); };
    render::Renderer renderer(vk::testing::gpuContext(), ro, sink);
    state::GraphicsState gs(&renderer, sink);
    rib::Reader reader(gs);
    reader.setDiagnosticHandler(sink);
    reader.readString(rib, "strings.rib");
    EXPECT_EQ(renderer.frames(), 1u);
    EXPECT_EQ(renderer.errorCount(), 0u);
    out.image = renderer.lastImage();
    out.stats = renderer.lastStats();
    return out;
  }
  std::filesystem::path dir_;
};

TEST_F(StringRender, InstancesDifferingInAStringParameterRenderTheirOwnColours) {
  writeShader("pick", R"(surface pick(string which = "red"; string unused = "") {
    if (which == "red") Ci = color(1, 0, 0);
    else if (concat(which, "!") == "green!") Ci = color(0, 1, 0);
    else Ci = color(0, 0, 1);
    Oi = 1;
  })");
  // Orthographic 64 x 32: the left half [-2,0] x [-1,1], the right half [0,2] x [-1,1].
  Rendered r = render(R"(
    Format 64 32 1
    Projection "orthographic"
    ScreenWindow -2 2 -1 1
    PixelSamples 2 2
    PixelFilter "box" 1 1
    WorldBegin
      Translate 0 0 5
      AttributeBegin
        Surface "pick" "string which" ["red"]
        Polygon "P" [-2 -1 0  0 -1 0  0 1 0  -2 1 0]
      AttributeEnd
      AttributeBegin
        Surface "pick" "string which" ["green"]
        Polygon "P" [0 -1 0  2 -1 0  2 1 0  0 1 0]
      AttributeEnd
      AttributeBegin
        Surface "pick" "string which" ["red"] "string unused" ["other"]
        Polygon "P" [-2 -1 -1  -1.5 -1 -1  -1.5 -0.5 -1  -2 -0.5 -1]
      AttributeEnd
    WorldEnd)");
  ASSERT_EQ(r.image.width, 64);
  for (int y = 2; y < 30; ++y) {
    for (int x = 2; x < 30; ++x) {
      EXPECT_EQ(r.at(x, y, 0), 1.0f) << x << "," << y;
      EXPECT_EQ(r.at(x, y, 1), 0.0f) << x << "," << y;
    }
    for (int x = 34; x < 62; ++x) {
      EXPECT_EQ(r.at(x, y, 0), 0.0f) << x << "," << y;
      EXPECT_EQ(r.at(x, y, 1), 1.0f) << x << "," << y;
      EXPECT_EQ(r.at(x, y, 2), 0.0f) << x << "," << y;
    }
  }
  // "red" and "green" are two kernels; the third instance differs only in a string that no
  // string operation reads, so it shares the "red" one.
  EXPECT_EQ(r.stats.groups, 2u);
}

TEST_F(StringRender, LightInstancesDifferingInAStringParameterAreSeparateLightTypes) {
  writeShader("modelight", R"(light modelight(string mode = "red"; float intensity = 1) {
    Cl = intensity * ((mode == "red") ? color(1, 0, 0) : color(0, 0, 1));
  })");
  writeShader("ambientonly", R"(surface ambientonly() { Ci = ambient(); Oi = 1; })");
  Rendered r = render(R"(
    Format 16 16 1
    Projection "orthographic"
    ScreenWindow -1 1 -1 1
    PixelSamples 2 2
    PixelFilter "box" 1 1
    WorldBegin
      LightSource "modelight" 1 "string mode" ["red"] "intensity" [0.5]
      LightSource "modelight" 2 "string mode" ["blue"] "intensity" [0.25]
      LightSource "modelight" 3 "string mode" ["red"] "intensity" [0.125]
      Surface "ambientonly"
      Translate 0 0 5
      Polygon "P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]
    WorldEnd)");
  ASSERT_EQ(r.image.width, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      EXPECT_FLOAT_EQ(r.at(x, y, 0), 0.625f) << x << "," << y;
      EXPECT_FLOAT_EQ(r.at(x, y, 1), 0.0f) << x << "," << y;
      EXPECT_FLOAT_EQ(r.at(x, y, 2), 0.25f) << x << "," << y;
    }
}

TEST_F(StringRender, ParameterBoundPerPointKeepsItsRowNextToAnInlineInstance) {
  // Specialised groups decode inline/default parameters without the per-point path; a
  // parameter bound to a varying primitive variable must still be read per point.
  writeShader("tint", R"(surface tint(float k = 0.25) { Ci = k; Oi = 1; })");
  Rendered r = render(R"(
    Format 64 32 1
    Projection "orthographic"
    ScreenWindow -2 2 -1 1
    PixelSamples 2 2
    PixelFilter "box" 1 1
    WorldBegin
      Translate 0 0 5
      Surface "tint"
      Polygon "P" [-2 -1 0  0 -1 0  0 1 0  -2 1 0] "varying float k" [0 1 1 0]
      Surface "tint" "k" [0.75]
      Polygon "P" [0 -1 0  2 -1 0  2 1 0  0 1 0]
    WorldEnd)");
  ASSERT_EQ(r.image.width, 64);
  for (int y = 2; y < 30; ++y) {
    for (int x = 1; x < 31; ++x) {
      double sx = -2 + 4 * (x + 0.5) / 64, k = (sx + 2) / 2;  // k is linear across the left half
      EXPECT_NEAR(r.at(x, y, 0), k, 0.05) << x << "," << y;
    }
    for (int x = 34; x < 62; ++x) EXPECT_EQ(r.at(x, y, 0), 0.75f) << x << "," << y;
  }
  EXPECT_LT(r.at(4, 16, 0), r.at(16, 16, 0));
  EXPECT_LT(r.at(16, 16, 0), r.at(28, 16, 0));
  EXPECT_EQ(r.stats.groups, 2u);  // the row-bound instance and the inline one
}

}  // namespace
}  // namespace tessera

namespace tessera {
namespace {

TEST_F(StringRender, UniformPrologueValuesArePerPrimitiveAndPerLightInstance) {
  // The uniform locals are computed once per grid (the surface) and once per light instance
  // (the light) by the kernel's prologue: each primitive and each light must see its own.
  // The second quad is bigger than one grid (ShadingRate 1 on 32 x 32 pixels), so its grids
  // use slots after the first quad's.
  writeShader("usurf", R"(surface usurf(float a = 0) {
    uniform float c = 0.5 * cos(a);
    color sum = 0;
    illuminance(P) { sum += Cl; }
    Ci = color(c, 0, 0) + sum;
    Oi = 1;
  })");
  writeShader("ulight", R"(light ulight(float intensity = 1; float angle = 0) {
    uniform float k = intensity * cos(angle);
    illuminate(point "shader" (0, 0, 0)) { Cl = color(0, k, sqrt(k)); }
  })");
  Rendered r = render(R"(
    Format 64 32 1
    Projection "orthographic"
    ScreenWindow -2 2 -1 1
    PixelSamples 2 2
    PixelFilter "box" 1 1
    ShadingRate 1
    WorldBegin
      LightSource "ulight" 1 "intensity" [0.5] "angle" [0.4]
      LightSource "ulight" 2 "intensity" [0.25] "angle" [1.2]
      Translate 0 0 5
      AttributeBegin
        Illuminate 2 0
        Surface "usurf" "a" [0.3]
        Polygon "P" [-2 -1 0  0 -1 0  0 1 0  -2 1 0]
      AttributeEnd
      AttributeBegin
        Surface "usurf" "a" [1.1]
        Polygon "P" [0 -1 0  2 -1 0  2 1 0  0 1 0]
      AttributeEnd
    WorldEnd)");
  ASSERT_EQ(r.image.width, 64);
  const double k1 = 0.5 * std::cos(0.4), k2 = 0.25 * std::cos(1.2);
  // Left: light 1 only; right: both lights.
  const double left[3] = {0.5 * std::cos(0.3), k1, std::sqrt(k1)};
  const double right[3] = {0.5 * std::cos(1.1), k1 + k2, std::sqrt(k1) + std::sqrt(k2)};
  for (int y = 2; y < 30; y += 3) {
    for (int x = 2; x < 30; x += 3)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.at(x, y, c), left[c], 1e-5) << x << "," << y;
    for (int x = 34; x < 62; x += 3)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.at(x, y, c), right[c], 1e-5) << x << "," << y;
  }
  EXPECT_GT(r.stats.grids, 2u);
}

TEST_F(StringRender, RandomDrawsPerGridNumbersAndUniformRandomOnePerGrid) {
  // One quad diced into many grids of one primitive, shaded "constant" (each micropolygon its
  // corners' mean): red is a uniform random() (one value per grid), green a varying one.
  writeShader("rnd", R"(surface rnd() {
    uniform float g = random();
    float p = random();
    Ci = color(g, p, 0);
    Oi = 1;
  })");
  Rendered r = render(R"(
    Format 64 64 1
    Projection "orthographic"
    ScreenWindow -1 1 -1 1
    PixelSamples 1 1
    PixelFilter "box" 1 1
    ShadingRate 1
    WorldBegin
      Translate 0 0 5
      Surface "rnd"
      Polygon "P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]
    WorldEnd)");
  ASSERT_EQ(r.image.width, 64);
  ASSERT_GT(r.stats.grids, 8u);
  std::map<float, int> reds;
  std::set<float> greens;
  double greenSum = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      ++reds[r.at(x, y, 0)];
      greens.insert(r.at(x, y, 1));
      greenSum += r.at(x, y, 1);
    }
  // A value per grid: as many reds as grids at most, each over a grid's micropolygons
  // (whole pixels: one sample each), and the grids differ.
  EXPECT_GT(reds.size(), r.stats.grids / 2);
  EXPECT_LE(reds.size(), r.stats.grids);
  for (auto [value, pixels] : reds) {
    EXPECT_GE(pixels, 16) << value;
    EXPECT_GT(value, 0.0f);
    EXPECT_LT(value, 1.0f);
  }
  // Every point its own number: the grids do not repeat one another's (a stream per point
  // index would give every grid the same greens).
  EXPECT_GT(greens.size(), size_t(64 * 64 * 9 / 10));
  EXPECT_NEAR(greenSum / (64 * 64), 0.5, 0.02);
}

TEST_F(StringRender, StatsPassesAreTheDocumentedOnesAndNoneEnclosesAnother) {
  // --stats sums the GPU passes into its total: an enclosing pass would count its inner ones
  // twice (an outer "hide" did so with hide.project). docs/ARCHITECTURE.md lists the passes.
  if (!vk::testing::gpuContext().hasTimestamps()) GTEST_SKIP() << "no GPU timestamps";
  writeShader("flat", R"(surface flat() { Ci = Cs; Oi = Os; })");
  Rendered r = render(R"(
    Format 32 32 1
    Projection "perspective" "fov" [40]
    WorldBegin
      Translate 0 0 5
      Surface "flat"
      Sphere 1 -1 1 360
      Opacity [0.5 0.5 0.5]
      Translate 0.5 0 -1
      Sphere 0.5 -0.5 0.5 360
    WorldEnd)");
  const std::set<std::string> documented = {
      "dice",         "shade.uniforms", "shade",       "hide.project", "hide.setup",
      "hide.bin",     "hide.clear",     "hide.raster", "hide.resolve", "hide.scan",
      "hide.scatter", "hide.sample",    "filter"};
  for (const auto& [name, ms] : r.stats.gpuMs) EXPECT_TRUE(documented.count(name)) << name;
  for (const char* must : {"dice", "shade", "hide.project", "hide.raster", "hide.sample", "filter"})
    EXPECT_TRUE(r.stats.gpuMs.count(must)) << must;
}

TEST_F(StringRender, LightListsBeyondTheFixedOnesAreReadPerGrid) {
  // Six quads with six different light lists: the first two lists get kernels of their own
  // (the list fixed at link time), the other four share one that reads each grid's list.
  writeShader("lsum", R"(surface lsum() {
    color sum = 0;
    illuminance(P) { sum += Cl; }
    Ci = sum;
    Oi = 1;
  })");
  writeShader("klight", R"(light klight(float intensity = 1; float angle = 0) {
    uniform float k = intensity * cos(angle);
    illuminate(point "shader" (0, 0, 0)) { Cl = color(k, 0, 0); }
  })");
  const float in[3] = {0.5f, 0.25f, 0.125f}, an[3] = {0.2f, 0.7f, 1.3f};
  // Which of the three lights each quad sees (bit l: light l + 1).
  const int on[6] = {1, 2, 4, 3, 5, 6};
  std::string rib = R"(Format 96 16 1
    Projection "orthographic"
    ScreenWindow -6 6 -1 1
    PixelSamples 1 1
    PixelFilter "box" 1 1
    WorldBegin
  )";
  for (int l = 0; l < 3; ++l)
    rib += "LightSource \"klight\" " + std::to_string(l + 1) + " \"intensity\" [" +
           std::to_string(in[l]) + "] \"angle\" [" + std::to_string(an[l]) + "]\n";
  rib += "Surface \"lsum\"\nTranslate 0 0 5\n";
  for (int q = 0; q < 6; ++q) {
    rib += "AttributeBegin\n";
    for (int l = 0; l < 3; ++l)
      rib += "Illuminate " + std::to_string(l + 1) + " " + ((on[q] >> l) & 1 ? "1" : "0") + "\n";
    float x0 = -6.0f + 2.0f * float(q);
    rib += "Polygon \"P\" [" + std::to_string(x0) + " -1 0  " + std::to_string(x0 + 2) + " -1 0  " +
           std::to_string(x0 + 2) + " 1 0  " + std::to_string(x0) + " 1 0]\nAttributeEnd\n";
  }
  rib += "WorldEnd\n";
  Rendered r = render(rib);
  ASSERT_EQ(r.image.width, 96);
  for (int q = 0; q < 6; ++q) {
    double want = 0;
    for (int l = 0; l < 3; ++l)
      if ((on[q] >> l) & 1) want += double(in[l]) * std::cos(double(an[l]));
    EXPECT_NEAR(r.at(16 * q + 8, 8, 0), want, 1e-5) << "quad " << q;
  }
  EXPECT_EQ(r.stats.groups, 3u);  // two fixed lists, one kernel reading the list per grid
}

TEST_F(StringRender, PrintfReachesTheRenderersOutputInPointOrder) {
  // One 3 x 3 grid (ShadingRate 16 on an 8 x 8 image): nine lines, point by point, s along u.
  writeShader("pr", R"(surface pr(float Kd = 0.25) {
    printf("Kd=%.2f s=%.3f t=%.1f\n", Kd, s, t);
    Ci = Kd;
    Oi = 1;
  })");
  Rendered r = render(R"(
    Format 8 8 1
    Projection "orthographic"
    ShadingRate 16
    WorldBegin
      Translate 0 0 5
      Surface "pr" "Kd" [0.5]
      Polygon "P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]
    WorldEnd)");
  ASSERT_EQ(r.stats.shadedPoints, 9u);
  std::string want;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      char line[64];
      std::snprintf(line, sizeof line, "Kd=0.50 s=%.3f t=%.1f\n", i * 0.5, j * 0.5);
      want += line;
    }
  EXPECT_EQ(r.printed, want);
}

TEST_F(StringRender, PrintfOfAPrimitiveSplitIntoGridsIsTheSameEveryRun) {
  // Records arrive in whatever order the GPU's atomics give; the output is sorted by
  // primitive, grid and point, so it is the same text every time.
  writeShader("pr2", R"(surface pr2() {
    printf("%.4f %.4f\n", u, v);
    Ci = 1;
    Oi = 1;
  })");
  const char* rib = R"(
    Format 64 64 1
    Projection "orthographic"
    ShadingRate 1
    WorldBegin
      Translate 0 0 5
      Surface "pr2"
      Polygon "P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0]
    WorldEnd)";
  Rendered a = render(rib), b = render(rib);
  ASSERT_GT(a.stats.grids, 4u);
  EXPECT_EQ(size_t(std::count(a.printed.begin(), a.printed.end(), '\n')), a.stats.shadedPoints);
  EXPECT_EQ(a.printed, b.printed);
}

// The dicer writes the rows of the optional globals (u, t, dPdu here) that some group of the
// frame reads, though the frame's first group reads none of them.
TEST_F(StringRender, GlobalsReadByAnyGroupOfTheFrameAreDiced) {
  writeShader("flat", R"(surface flat() { Ci = color(0.25, 0.5, 0.75); Oi = 1; })");
  writeShader("uvs", R"(surface uvs() { Ci = color(u, t, 0.5 * length(dPdu)); Oi = 1; })");
  // Orthographic 64 x 32 over [-2, 2] x [-1, 1]: "flat" on the left half, then a bilinear
  // patch on the right half with u = x / 2 (pixel x: u = (x + 0.5 - 32) / 32) and v = t from
  // the top (y = 1) down, dPdu = (2, 0, 0).
  Rendered r = render(R"(
    Format 64 32 1
    Projection "orthographic"
    ScreenWindow -2 2 -1 1
    PixelSamples 4 4
    PixelFilter "box" 1 1
    ShadingInterpolation "smooth"
    WorldBegin
      Translate 0 0 5
      AttributeBegin
        Surface "flat"
        Polygon "P" [-2 -1 0  0 -1 0  0 1 0  -2 1 0]
      AttributeEnd
      AttributeBegin
        Surface "uvs"
        Patch "bilinear" "P" [0 1 0  2 1 0  0 -1 0  2 -1 0]
      AttributeEnd
    WorldEnd)");
  ASSERT_EQ(r.image.width, 64);
  for (int y = 1; y < 31; ++y) {
    for (int x = 1; x < 31; ++x) {
      ASSERT_NEAR(r.at(x, y, 0), 0.25f, 1e-6) << x << "," << y;
      ASSERT_NEAR(r.at(x, y, 2), 0.75f, 1e-6) << x << "," << y;
    }
    for (int x = 33; x < 63; ++x) {
      // Jittered samples average to the pixel centre within a small fraction of a pixel.
      ASSERT_NEAR(r.at(x, y, 0), (x + 0.5 - 32) / 32, 0.01) << x << "," << y;
      ASSERT_NEAR(r.at(x, y, 1), (y + 0.5) / 32, 0.01) << x << "," << y;
      ASSERT_NEAR(r.at(x, y, 2), 1.0, 1e-4) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace tessera
