// End-to-end tests of issue 2: RIB text is rendered through the graphics state, the split and
// dice stage, the SL shading groups and the hider; every expected value is computed here from
// the RISpec formulas (shaders, filters, projection), never from renderer code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include <unistd.h>

#include "runtime/output/Display.h"
#include "runtime/render/Renderer.h"
#include "runtime/state/GraphicsState.h"
#include "runtime/vk/testing/GpuTest.h"
#include "tessera/rib/Reader.h"

namespace tessera {
namespace {

using vk::testing::GpuTest;

struct Rendered {
  hider::Image image;
  std::vector<std::string> messages;
  size_t errors = 0;
  float at(int x, int y, int c) const { return image.rgba[size_t(y * image.width + x) * 4 + c]; }
};

// quantizeOnDevice false: the float image too (the tests read it) where a display is written.
Rendered render(const std::string& rib, bool writeDisplays = false, bool quantizeOnDevice = false) {
  Rendered out;
  render::RenderOptions ro;
  ro.writeDisplays = writeDisplays;
  ro.quantizeOnDevice = quantizeOnDevice;
  ro.standardShaderDirs = {TESSERA_TEST_SHADER_DIR};
  auto sink = [&](const rib::Diagnostic& d) {
    out.messages.push_back(rib::formatDiagnostic(d));
    if (d.severity == rib::Severity::Error) ++out.errors;
  };
  render::Renderer renderer(vk::testing::gpuContext(), ro, sink);
  state::GraphicsState gs(&renderer, sink);
  rib::Reader reader(gs);
  reader.setDiagnosticHandler(sink);
  reader.readString(rib, "test.rib");
  EXPECT_EQ(renderer.frames(), 1u);
  out.image = renderer.lastImage();
  out.errors += renderer.errorCount();
  for (const std::string& m : out.messages) ADD_FAILURE() << m;
  return out;
}

// RISpec 3.2 pixel filters (RiBoxFilter ... RiSincFilter), x and y in pixels from the centre.
double filterWeight(const std::string& name, double x, double y, double xw, double yw) {
  if (std::fabs(x) > xw / 2 || std::fabs(y) > yw / 2) return 0;
  if (name == "box") return 1;
  if (name == "triangle")
    return ((xw / 2 - std::fabs(x)) / (xw / 2)) * ((yw / 2 - std::fabs(y)) / (yw / 2));
  if (name == "gaussian") {
    x *= 2 / xw;
    y *= 2 / yw;
    return std::exp(-2 * (x * x + y * y));
  }
  if (name == "catmull-rom") {
    double r2 = x * x + y * y, r = std::sqrt(r2);
    if (r >= 2) return 0;
    return r < 1 ? 3 * r * r2 - 5 * r2 + 2 : -r * r2 + 5 * r2 - 8 * r + 4;
  }
  if (name == "sinc") {
    // RISpec 3.2 RiSincFilter, with its cosine window.
    auto s1 = [](double t, double w) {
      if (t == 0) return 1.0;
      t *= M_PI;
      return std::cos(0.5 * t / w) * std::sin(t) / t;
    };
    return s1(x, xw) * s1(y, yw);
  }
  return 0;
}

// The gaussian-2x2-filtered value of f around the pixel centre (cx, cy) (raster coordinates).
double filtered(const std::function<double(double, double)>& f, double cx, double cy) {
  double s = 0, w = 0;
  const int n = 12;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double dx = -1 + 2 * (i + 0.5) / n, dy = -1 + 2 * (j + 0.5) / n;
      double k = filterWeight("gaussian", dx, dy, 2, 2);
      s += k * f(cx + dx, cy + dy);
      w += k;
    }
  return s / w;
}

// Test 1: matte + distantlight: Kd * Cs * intensity * N.L in the interior within 1%. Shaded
// "smooth", every interior pixel; with the RISpec default "constant" (each micropolygon flat,
// its corners' mean), the issue's criterion (at least 20 interior pixels within 1%) and every
// interior pixel within the faceting error of one-pixel micropolygons (2.5%; 1.7% measured),
// and at least 98% of them within 1%.
TEST_F(GpuTest, MatteSphereUnderDistantLightIsLambertian) {
  for (const char* interpolation : {"smooth", "constant"}) {
    SCOPED_TRACE(interpolation);
    const bool smooth = std::string(interpolation) == "smooth";
    // Orthographic camera: ScreenWindow [-1.5,1.5]^2 on 96x96 pixels; unit sphere at z = 5.
    Rendered r = render(std::string(R"(
    Format 96 96 1
    Projection "orthographic"
    ScreenWindow -1.5 1.5 -1.5 1.5
    PixelSamples 4 4
    PixelFilter "gaussian" 2 2
    Translate 0 0 5
    WorldBegin
      LightSource "distantlight" 1 "intensity" [1.2] "from" [0 0 0] "to" [1 -1 2]
      Surface "matte" "Ka" [0] "Kd" [0.8]
      Color [1 0.5 0.25])") +
                        (smooth ? "\n      ShadingInterpolation \"smooth\"" : "") + R"(
      Sphere 1 -1 1 360
    WorldEnd)");
    ASSERT_EQ(r.image.width, 96);
    // Direction towards the light: -(to - from), normalised.
    double L[3] = {-1 / std::sqrt(6.0), 1 / std::sqrt(6.0), -2 / std::sqrt(6.0)};
    double Cs[3] = {1, 0.5, 0.25};
    auto toScreen = [](double px, double py, double* x, double* y) {
      *x = -1.5 + 3 * px / 96;
      *y = 1.5 - 3 * py / 96;
    };
    int checked = 0, within1 = 0;
    double worst = 0;
    for (int py = 0; py < 96; ++py)
      for (int px = 0; px < 96; ++px) {
        double x, y;
        toScreen(px + 0.5, py + 0.5, &x, &y);
        if (x * x + y * y > 0.8 * 0.8) continue;  // interior only (filter support off the edge)
        auto lambert = [&](double rx, double ry) {
          double sx, sy;
          toScreen(rx, ry, &sx, &sy);
          double nz = -std::sqrt(std::max(0.0, 1 - sx * sx - sy * sy));
          return std::max(0.0, sx * L[0] + sy * L[1] + nz * L[2]);
        };
        double ndotl = filtered(lambert, px + 0.5, py + 0.5);
        if (ndotl < 0.2) continue;
        double pixelWorst = 0;
        for (int c = 0; c < 3; ++c) {
          double expect = 0.8 * Cs[c] * 1.2 * ndotl;
          pixelWorst = std::max(pixelWorst, std::fabs(r.at(px, py, c) - expect) / expect);
          ASSERT_NEAR(r.at(px, py, c), expect, (smooth ? 0.01 : 0.025) * expect)
              << px << "," << py << " c" << c;
        }
        EXPECT_NEAR(r.at(px, py, 3), 1.0, 1e-4);
        within1 += pixelWorst <= 0.01;
        worst = std::max(worst, pixelWorst);
        ++checked;
      }
    EXPECT_GE(checked, 20);
    EXPECT_GE(within1, 20);
    // Faceting leaves only a few pixels beyond 1% (10 of 1949 measured), not a region.
    EXPECT_GE(within1, 0.98 * checked);
    RecordProperty(std::string(interpolation) + "_worst_relative_error", std::to_string(worst));
    RecordProperty(std::string(interpolation) + "_within_1_percent",
                   std::to_string(within1) + " of " + std::to_string(checked));
  }
}

// Test 2: sum of alpha = area of the perspective projection of a sphere (an ellipse).
TEST_F(GpuTest, SphereCoverageEqualsProjectedEllipseArea) {
  // Cone of half-angle alpha around the axis c, at angle theta from +z, cut by the plane z = 1:
  // an ellipse of area pi cos(a) sin^2(a) / (cos^2(a) - sin^2(theta))^(3/2).
  double d = std::sqrt(0.8 * 0.8 + 36), a = std::asin(1 / d), th = std::atan2(0.8, 6.0);
  double A = std::cos(a) * std::cos(a) - std::sin(th) * std::sin(th);
  double area = M_PI * std::cos(a) * std::sin(a) * std::sin(a) / std::pow(A, 1.5);
  double pixelsPerUnit = 200 / (2 * std::tan(20 * M_PI / 180));  // screen window [-1,1]
  double expect = area * pixelsPerUnit * pixelsPerUnit;
  // Whichever side is visible, the silhouette is the same: one-sided with the normals turned
  // inward shows the inside of the far half (the near half faces away and is not drawn); a
  // two-sided closed opaque sphere has its hidden back dropped by the hider (outward normals,
  // which a mirroring transform turns against dPdu x dPdv).
  for (const char* sides :
       {"", "Sides 1", "Sides 1 ReverseOrientation", "ReverseOrientation", "Scale 1 -1 1",
        "Scale 1 -1 1 Sides 1", "Scale 1 -1 1 Sides 1 ReverseOrientation"}) {
    SCOPED_TRACE(sides);
    // Sphere radius 1 at camera (0.8, 0, 6) (all of it on screen); fov 40 on 200x200.
    Rendered r = render(std::string(R"(
      Format 200 200 1
      Projection "perspective" "fov" [40]
      PixelSamples 4 4
      Translate 0.8 0 6
      WorldBegin
        Surface "constant"
        )") + sides + R"(
        Sphere 1 -1 1 360
      WorldEnd)");
    double sum = 0;
    for (size_t i = 0; i < r.image.rgba.size(); i += 4) sum += r.image.rgba[i + 3];
    EXPECT_NEAR(sum, expect, 0.005 * expect);
  }
}

// Test 3: no pinholes: inside the silhouette every pixel is fully covered.
TEST_F(GpuTest, NoPinholesEdgeOnSphereAndFoldedPatch) {
  // A sphere with its poles on the silhouette (latitudes seen edge-on), orthographic.
  Rendered s = render(R"(
    Format 128 128 1
    Projection "orthographic"
    ScreenWindow -1.25 1.25 -1.25 1.25
    PixelSamples 4 4
    Translate 0 0 5
    WorldBegin
      Surface "constant"
      Rotate 90 1 0 0
      Sphere 1 -1 1 360
    WorldEnd)");
  int inside = 0;
  for (int py = 0; py < 128; ++py)
    for (int px = 0; px < 128; ++px) {
      double x = -1.25 + 2.5 * (px + 0.5) / 128, y = 1.25 - 2.5 * (py + 0.5) / 128;
      double margin = 2.5 / 128 * 1.5;  // filter radius + half a pixel
      if (std::sqrt(x * x + y * y) > 1 - margin) continue;
      ++inside;
      ASSERT_GT(s.at(px, py, 3), 0.9999) << "pinhole near pixel " << px << "," << py;
    }
  EXPECT_GT(inside, 7000);

  // A bicubic Bezier patch folded over in x: x(u) = 9u(1-u) (control x 0 3 3 0) reaches 2.25 at
  // the fold, where the surface is seen exactly edge-on; y = 3v; depth varies with u.
  Rendered p = render(R"(
    Format 128 128 1
    Projection "orthographic"
    ScreenWindow -0.5 3.5 -0.5 3.5
    PixelSamples 4 4
    Translate 0 0 5
    WorldBegin
      Surface "constant"
      Patch "bicubic" "P" [
        0 0 0   3 0 1   3 0 2   0 0 3
        0 1 0   3 1 1   3 1 2   0 1 3
        0 2 0   3 2 1   3 2 2   0 2 3
        0 3 0   3 3 1   3 3 2   0 3 3 ]
    WorldEnd)");
  int inPatch = 0;
  for (int py = 0; py < 128; ++py)
    for (int px = 0; px < 128; ++px) {
      double x = -0.5 + 4.0 * (px + 0.5) / 128, y = 3.5 - 4.0 * (py + 0.5) / 128;
      double margin = 4.0 / 128 * 1.5;
      if (x < margin || x > 2.25 - margin || y < margin || y > 3 - margin) continue;
      ++inPatch;
      ASSERT_GT(p.at(px, py, 3), 0.9999) << "pinhole near pixel " << px << "," << py;
    }
  EXPECT_GT(inPatch, 5000);
}

// Test 4: two Opacity 0.5 quads composite front to back whatever the submission order.
TEST_F(GpuTest, TransparentQuadsCompositeInDepthOrder) {
  const char* header = R"(
    Format 64 32 1
    Projection "orthographic"
    ScreenWindow 0 64 0 32
    PixelSamples 2 2
    PixelFilter "box" 1 1
    WorldBegin
      Surface "constant"
      Opacity [0.5 0.5 0.5]
  )";
  // Red quad x in [8, 40] at z = 5 (front); green x in [24, 56] at z = 6 (behind).
  const char* red = "Color [1 0 0] Polygon \"P\" [8 0 5  40 0 5  40 32 5  8 32 5]\n";
  const char* green = "Color [0 1 0] Polygon \"P\" [24 0 6  56 0 6  56 32 6  24 32 6]\n";
  for (int order = 0; order < 2; ++order) {
    std::string rib =
        std::string(header) + (order ? green : red) + (order ? red : green) + "WorldEnd";
    Rendered r = render(rib);
    auto expectPixel = [&](int x, std::array<float, 4> e) {
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(r.at(x, 16, c), e[c], 2e-3) << "x=" << x << " c" << c << " order " << order;
    };
    expectPixel(15, {0.5f, 0, 0, 0.5f});       // red alone: Ci = Oi * Cs, alpha 0.5
    expectPixel(48, {0, 0.5f, 0, 0.5f});       // green alone
    expectPixel(32, {0.5f, 0.25f, 0, 0.75f});  // red over green: 0.5 R + 0.5 * 0.5 G
    expectPixel(2, {0, 0, 0, 0});              // nothing
  }
}

// Test 5: a vertical edge rendered with each pixel filter follows the filter's integral profile.
TEST_F(GpuTest, VerticalEdgeFollowsFilterProfile) {
  struct F {
    const char* name;
    double w;
  };
  F filters[] = {{"box", 1}, {"triangle", 2}, {"catmull-rom", 4}, {"gaussian", 2}, {"sinc", 4}};
  const double edge = 32.375;  // raster x of the edge (on the 8x8 stratum lines)
  for (const F& f : filters) {
    char rib[1024];
    std::snprintf(rib, sizeof rib, R"(
      Format 64 16 1
      Projection "orthographic"
      ScreenWindow 0 64 0 16
      PixelSamples 8 8
      PixelFilter "%s" %g %g
      WorldBegin
        Surface "constant"
        Polygon "P" [%g -20 5  100 -20 5  100 40 5  %g 40 5]
      WorldEnd)",
                  f.name, f.w, f.w, edge, edge);
    Rendered r = render(rib);
    for (int px = 20; px < 44; ++px) {
      double c = px + 0.5, num = 0, den = 0;
      const int n = 400;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          double dx = -f.w / 2 + f.w * (i + 0.5) / n, dy = -f.w / 2 + f.w * (j + 0.5) / n;
          double k = filterWeight(f.name, dx, dy, f.w, f.w);
          den += k;
          if (c + dx >= edge) num += k;
        }
      double expect = num / den;
      EXPECT_NEAR(r.at(px, 8, 3), expect, 0.02) << f.name << " px " << px;
      EXPECT_NEAR(r.at(px, 8, 0), expect, 0.02) << f.name << " px " << px;
    }
  }
}

// Test 6: plastic under a pointlight and a spotlight, against the RISpec formulas per pixel.
TEST_F(GpuTest, PlasticWithPointAndSpotLightsMatchesSpecFormulas) {
  Rendered r = render(R"(
    Format 128 128 1
    Projection "perspective" "fov" [30]
    PixelSamples 4 4
    PixelFilter "gaussian" 2 2
    WorldBegin
      LightSource "pointlight" 1 "intensity" [6] "from" [2 2 1]
      LightSource "spotlight" 2 "intensity" [30] "from" [-2 1 0] "to" [0 0 5]
                  "coneangle" [0.35] "conedeltaangle" [0.1]
      Surface "plastic" "Ka" [0] "Kd" [0.6] "Ks" [0.4] "roughness" [0.3]
      Color [0.8 0.6 0.4]
      Translate 0 0 5
      Sphere 1 -1 1 360
    WorldEnd)");
  double tanHalf = std::tan(15 * M_PI / 180), C[3] = {0, 0, 5};
  double pl[3] = {2, 2, 1}, sf[3] = {-2, 1, 0}, st[3] = {0, 0, 5};
  double Cs[3] = {0.8, 0.6, 0.4};
  auto sub = [](const double* a, const double* b, double* o) {
    for (int i = 0; i < 3; ++i) o[i] = a[i] - b[i];
  };
  auto dot = [](const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  auto norm = [&](double* a) {
    double l = std::sqrt(dot(a, a));
    for (int i = 0; i < 3; ++i) a[i] /= l;
  };
  auto smoothstep = [](double a, double b, double x) {
    if (x <= a) return 0.0;
    if (x >= b) return 1.0;
    double t = (x - a) / (b - a);
    return t * t * (3 - 2 * t);
  };
  // Shading at raster position (rx, ry); returns false off the sphere.
  auto shade = [&](double rx, double ry, double* out) {
    double d[3] = {(-1 + 2 * rx / 128) * tanHalf, (1 - 2 * ry / 128) * tanHalf, 1};
    double b = -2 * dot(d, C), a = dot(d, d), cc = dot(C, C) - 1, disc = b * b - 4 * a * cc;
    if (disc < 0) return false;
    double t = (-b - std::sqrt(disc)) / (2 * a), P[3], N[3], V[3];
    for (int i = 0; i < 3; ++i) P[i] = t * d[i], V[i] = -d[i];
    sub(P, C, N);
    norm(N);
    norm(V);
    double diff = 0, spec = 0;
    auto addLight = [&](const double* Lvec, double Cl) {
      double L[3] = {Lvec[0], Lvec[1], Lvec[2]};
      norm(L);
      if (dot(L, N) <= 0) return;  // illuminance cone: the hemisphere around Nf
      diff += Cl * dot(L, N);
      double H[3] = {L[0] + V[0], L[1] + V[1], L[2] + V[2]};
      norm(H);
      spec += Cl * std::pow(std::max(0.0, dot(N, H)), 1 / 0.3);
    };
    double Lp[3];
    sub(pl, P, Lp);
    addLight(Lp, 6 / dot(Lp, Lp));
    double A[3], Ls[3], Lfrom[3];
    sub(st, sf, A);
    norm(A);
    sub(P, sf, Lfrom);  // light shader's L: from the light to the surface
    double cosangle = dot(Lfrom, A) / std::sqrt(dot(Lfrom, Lfrom));
    if (cosangle >= std::cos(0.35)) {
      double atten = std::pow(cosangle, 2) / dot(Lfrom, Lfrom) *
                     smoothstep(std::cos(0.35), std::cos(0.35 - 0.1), cosangle);
      sub(sf, P, Ls);
      addLight(Ls, 30 * atten);
    }
    for (int c = 0; c < 3; ++c) out[c] = Cs[c] * 0.6 * diff + 0.4 * spec;
    return true;
  };
  int checked = 0;
  double worst = 0;
  for (int py = 0; py < 128; ++py)
    for (int px = 0; px < 128; ++px) {
      // Only pixels whose whole filter support lies on the sphere.
      bool all = true;
      double tmp[3];
      for (int k = 0; k < 9 && all; ++k)
        all = shade(px + 0.5 + (k % 3 - 1) * 1.5, py + 0.5 + (k / 3 - 1) * 1.5, tmp);
      if (!all) continue;
      for (int c = 0; c < 3; ++c) {
        double expect = filtered(
            [&](double x, double y) {
              double o[3];
              shade(x, y, o);
              return o[c];
            },
            px + 0.5, py + 0.5);
        double got = r.at(px, py, c);
        worst = std::max(worst, std::fabs(got - expect));
        ASSERT_NEAR(got, expect, 0.02 * expect + 0.004) << px << "," << py << " c" << c;
      }
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  RecordProperty("worst_abs_error", std::to_string(worst));
}

// ShadingInterpolation (RISpec 3.2 section 4.2.8; the default is "constant"). A bilinear patch
// whose red ramps linearly across the frame (Cs = u), big micropolygons (ShadingRate 16), a
// 1x1 box filter: "smooth" pixels are the ramp at their centres; "constant" pixels inside one
// micropolygon all have its corners' mean, the ramp at its centre.
// 64 x 16 pixels over x in [-2, 2], y in [-0.5, 0.5], a "constant" surface.
const char* const kRampHeader = R"(
    Format 64 16 1
    Projection "orthographic"
    ScreenWindow -2 2 -0.5 0.5
    PixelSamples 4 4
    PixelFilter "box" 1 1
    ShadingRate 16
    Translate 0 0 5
    WorldBegin
      Surface "constant"
)";
std::string rampScene(const std::string& interpolation, const std::string& extra = "") {
  // The patch covers x in [-1.5, 1.5] = pixels [8, 56).
  return kRampHeader +
         (interpolation.empty() ? "" : "      ShadingInterpolation \"" + interpolation + "\"") +
         R"(
      Patch "bilinear" "P" [-1.5 1 0  1.5 1 0  -1.5 -1 0  1.5 -1 0]
                       "Cs" [0 0 0  1 0 0  0 0 0  1 0 0]
    )" + extra +
         "\n    WorldEnd";
}
double rampAt(int px) {
  return (-2 + (px + 0.5) / 16.0 + 1.5) / 3;
}

TEST_F(GpuTest, SmoothShadingInterpolatesAcrossMicropolygons) {
  Rendered r = render(rampScene("smooth"));
  for (int y = 0; y < 16; ++y)
    for (int x = 9; x < 55; ++x) {
      // Jittered samples average to the pixel centre within a small fraction of a pixel.
      ASSERT_NEAR(r.at(x, y, 0), rampAt(x), 2e-3) << x << "," << y;
      ASSERT_NEAR(r.at(x, y, 3), 1.0, 1e-5);
    }
}

TEST_F(GpuTest, ConstantShadingGivesEachMicropolygonTheMeanOfItsCorners) {
  for (const char* interpolation : {"constant", ""}) {  // "": the RISpec default
    SCOPED_TRACE(std::string("ShadingInterpolation \"") + interpolation + "\"");
    Rendered r = render(rampScene(interpolation));
    for (int y = 0; y < 16; ++y) {
      // Runs of equal pixels: the pixels inside one micropolygon.
      std::vector<std::pair<int, int>> runs;  // [first, last]
      int equalPairs = 0;
      for (int x = 9; x < 55; ++x) {
        bool same = x > 9 && r.at(x, y, 0) == r.at(x - 1, y, 0);
        equalPairs += same;
        if (same)
          runs.back().second = x;
        else
          runs.push_back({x, x});
        ASSERT_NEAR(r.at(x, y, 3), 1.0, 1e-5);
      }
      // Micropolygons about 4 pixels wide: most neighbours share one (smooth shading gives
      // none: the ramp differs by 1/48 per pixel).
      EXPECT_GE(equalPairs, 20) << "row " << y;
      // The n micropolygons across split u evenly, so a micropolygon's mean is (k + 1/2) / n:
      // n from the step between the values of neighbouring runs.
      std::vector<double> values;
      for (auto [a, b] : runs)
        if (b > a) values.push_back(r.at(a, y, 0));
      ASSERT_GE(values.size(), 6u) << "row " << y;
      double step = 1;
      for (size_t i = 1; i < values.size(); ++i)
        step = std::min(step, std::fabs(values[i] - values[i - 1]));
      const double n = std::round(1 / step);
      ASSERT_GE(n, 6);
      for (auto [a, b] : runs) {
        if (b == a) continue;
        double k = r.at(a, y, 0) * n - 0.5;
        EXPECT_NEAR(k, std::round(k), 1e-3) << "run " << a << ".." << b << " row " << y;
        // ... and it is the micropolygon around the run (not a neighbour, 1/n away): the run
        // lies inside it, so its centre is within half a micropolygon of the run's centre.
        EXPECT_NEAR(r.at(a, y, 0), rampAt(a) + (b - a) / 96.0, 0.5 / n) << a << ".." << b;
      }
    }
  }
}

// One frame with constant and smooth opaque grids (the smooth raster, the filter's mixed colour
// source) gives each patch exactly the pixels it gets alone (by-name and own colours).
TEST_F(GpuTest, ConstantAndSmoothGridsInOneFrameMatchTheirSeparateRenders) {
  const std::string header = kRampHeader;
  const std::string left = R"(AttributeBegin ShadingInterpolation "constant"
      Patch "bilinear" "P" [-1.9 1 0  -0.1 1 0  -1.9 -1 0  -0.1 -1 0] "Cs" [0 0 1  1 0 1  0 0 1  1 0 1]
      AttributeEnd
  )";
  const std::string right = R"(AttributeBegin ShadingInterpolation "smooth"
      Patch "bilinear" "P" [0.1 1 0  1.9 1 0  0.1 -1 0  1.9 -1 0] "Cs" [0 1 0  1 1 0  0 1 0  1 1 0]
      AttributeEnd
  )";
  Rendered both = render(header + left + right + "WorldEnd");
  Rendered l = render(header + left + "WorldEnd");
  Rendered rr = render(header + right + "WorldEnd");
  int covered = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 4; ++c) {
        ASSERT_NEAR(both.at(x, y, c), l.at(x, y, c) + rr.at(x, y, c), 1e-6)
            << x << "," << y << " c" << c;
        covered += c == 3 && both.at(x, y, 3) > 0.999f;
      }
  EXPECT_GE(covered, 16 * 50);
}

// A transparent "constant" quad over a "constant" ramp: the layered compositor takes the
// raster's winner by name and the quad's own mean colour: Ci + (1 - Oi) * behind.
TEST_F(GpuTest, TransparentConstantQuadCompositesOverTheConstantColourBehindIt) {
  const std::string front = R"(Color [0 1 0] Opacity [0.5 0.5 0.5]
      Polygon "P" [-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1])";
  Rendered behind = render(rampScene("constant"));
  Rendered both = render(rampScene("constant", front));
  int checked = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 18; x < 46; ++x) {  // inside the quad (x in [-1, 1]: pixels [16, 48))
      // What is behind is the constant ramp (within a micropolygon, 4 pixels, of the ramp).
      ASSERT_NEAR(behind.at(x, y, 0), rampAt(x), 4.0 / 48) << x << "," << y;
      EXPECT_NEAR(both.at(x, y, 0), 0.5 * behind.at(x, y, 0), 1e-5) << x << "," << y;
      EXPECT_NEAR(both.at(x, y, 1), 0.5, 1e-5) << x << "," << y;
      EXPECT_NEAR(both.at(x, y, 3), 1.0, 1e-5) << x << "," << y;
      ++checked;
    }
  EXPECT_EQ(checked, 16 * 28);
}

// A 16 x 16 orthographic frame, one raster unit per pixel, box-filtered, "constant" surface.
const char* const kOrtho16Constant = R"(
    Format 16 16 1
    Projection "orthographic"
    ScreenWindow 0 16 0 16
    PixelSamples 2 2
    PixelFilter "box" 1 1
    WorldBegin
      Surface "constant"
)";

// Cs and Os come from a primitive variable (a point-block row the dicer fills) where the
// primitive has one, else from Color / Opacity (with the grid record); each independently.
TEST_F(GpuTest, PrimitiveVariablesOverrideColorAndOpacityEachOnItsOwn) {
  const std::string header = std::string(kOrtho16Constant) + R"(
      Color [1 0 0]
      Opacity [1 1 1]
  )";
  // A constant Cs primitive variable over the attribute colour, opacity from the attribute.
  Rendered a =
      render(header +
             R"(Polygon "P" [0 0 5  16 0 5  16 16 5  0 16 5] "constant color Cs" [0.2 0.4 0.6]
    WorldEnd)");
  // The attribute colour with a varying Os primitive variable.
  Rendered b = render(header + R"(Color [0.5 0.25 1]
      Polygon "P" [0 0 5  16 0 5  16 16 5  0 16 5] "varying color Os" [0.5 0.5 0.5  0.5 0.5 0.5  0.5 0.5 0.5  0.5 0.5 0.5]
    WorldEnd)");
  for (int y = 1; y < 15; ++y)
    for (int x = 1; x < 15; ++x) {
      const float ea[4] = {0.2f, 0.4f, 0.6f, 1.0f}, eb[4] = {0.25f, 0.125f, 0.5f, 0.5f};
      for (int c = 0; c < 4; ++c) {
        ASSERT_NEAR(a.at(x, y, c), ea[c], 1e-5) << x << "," << y << " c" << c;
        ASSERT_NEAR(b.at(x, y, c), eb[c], 1e-5) << x << "," << y << " c" << c;
      }
    }
}

// Depth is filtered only when a display of the frame stores it: the image's z holds the
// nearest sample's camera depth then (the quad at z = 5 everywhere), and nothing otherwise.
TEST_F(GpuTest, DepthIsFilteredOnlyForADisplayThatStoresIt) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tessera_depth_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto frame = [&](const std::string& displays) {
    return render(displays + kOrtho16Constant + R"(
        Color [0.2 0.4 0.6]
        Polygon "P" [0 0 5  16 0 5  16 16 5  0 16 5]
      WorldEnd)",
                  true);
  };
  const std::string rgba = "Display \"" + (dir / "rgba.tif").string() + "\" \"file\" \"rgba\"\n";
  const std::string z = "Display \"+" + (dir / "z.tif").string() + "\" \"file\" \"z\"\n";
  Rendered colourOnly = frame(rgba), withDepth = frame(rgba + z);
  EXPECT_TRUE(colourOnly.image.z.empty());
  ASSERT_EQ(withDepth.image.z.size(), 16u * 16u);
  for (int y = 1; y < 15; ++y)
    for (int x = 1; x < 15; ++x) {
      ASSERT_NEAR(withDepth.image.z[size_t(y) * 16 + x], 5.0f, 1e-5) << x << "," << y;
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(colourOnly.at(x, y, c), withDepth.at(x, y, c));
        ASSERT_NEAR(colourOnly.at(x, y, c), 0.2f * float(c + 1), 1e-5);
      }
    }
  EXPECT_TRUE(std::filesystem::exists(dir / "rgba.tif"));
  EXPECT_TRUE(std::filesystem::exists(dir / "z.tif"));
  std::filesystem::remove_all(dir);
}

// A frame whose only display stores 8-bit RGBA is quantized by the filter pass (no float
// image): its bytes, and the file, are exactly those the display would make of the float image
// (Exposure, Quantize with its dither noise per pixel and channel, crop window indices), for
// opaque constant, smooth and transparent micropolygons alike.
TEST_F(GpuTest, FilterQuantizesTheOnlyDisplayAsTheDisplayWould) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tessera_quantize_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto bytesOf = [](const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(f), {});
  };
  struct Case {
    std::string options, world;
    output::DisplaySpec spec;  // as the renderer makes it (the float image is quantized so)
  };
  const std::string sphere = R"(
      LightSource "ambientlight" 1 "intensity" [0.1]
      LightSource "distantlight" 2 "intensity" [0.9] "from" [-1 1 -1] "to" [0 0 0]
      Color [0.8 0.3 0.2]
      Surface "plastic"
      Sphere 1 -1 1 360)";
  std::vector<Case> cases(3);
  cases[0].world = sphere;  // default Quantize: dither 0.5, empty pixels stay 0
  cases[1].options = "Quantize \"rgba\" 200 10 240 1\nCropWindow 0.1 0.8 0.2 0.9\n";
  cases[1].world = sphere;  // noise on empty pixels too, clamped to [10, 240], cropped
  cases[1].spec.colorQuantize = output::Quantize{200, 10, 240, 1};
  cases[2].world = R"(
      ShadingInterpolation "smooth"
      Surface "matte"
      LightSource "ambientlight" 1 "intensity" [1]
      Color [0.2 0.9 0.4]
      Sphere 1 -1 1 360
      Opacity [0.5 0.5 0.5]
      Color [0.9 0.1 0.1]
      Translate 0.5 0 -1.5
      Sphere 0.6 -0.6 0.6 360)";
  for (size_t i = 0; i < cases.size(); ++i) {
    Case& c = cases[i];
    std::string files[2];
    hider::Image images[2];
    for (int onDevice = 0; onDevice < 2; ++onDevice) {
      files[onDevice] =
          (dir / ("case" + std::to_string(i) + "_" + std::to_string(onDevice) + ".tif")).string();
      Rendered r = render(
          "FrameBegin 7\nDisplay \"" + files[onDevice] + "\" \"file\" \"rgba\"\n" + c.options +
              "Format 96 72 1\nProjection \"perspective\" \"fov\" [30]\nPixelSamples 4 4\n"
              "PixelFilter \"gaussian\" 2 2\nTranslate 0 0 4\nWorldBegin\n" +
              c.world + "\nWorldEnd\nFrameEnd\n",
          true, onDevice != 0);
      EXPECT_EQ(r.errors, 0u);
      images[onDevice] = std::move(r.image);
    }
    const hider::Image& floats = images[0];
    const hider::Image& device = images[1];
    const size_t n = size_t(device.width) * device.height;
    ASSERT_EQ(device.width, floats.width) << i;
    ASSERT_EQ(device.height, floats.height) << i;
    EXPECT_EQ(device.width, i == 1 ? 67 : 96) << i;  // 96 x (0.8 - 0.1), rounded up
    EXPECT_TRUE(device.rgba.empty()) << i;
    ASSERT_EQ(device.rgba8.size(), n * 4) << i;
    ASSERT_EQ(floats.rgba.size(), n * 4) << i;
    c.spec.name = files[0];
    c.spec.type = "file";
    c.spec.mode = "rgba";
    c.spec.fullWidth = 96;
    c.spec.fullHeight = 72;
    c.spec.ditherSeed = 7;
    output::PixelData expected = output::prepare(floats, c.spec);
    ASSERT_EQ(expected.bytes.size(), n * 4) << i;
    size_t differing = 0, covered = 0;
    for (size_t k = 0; k < n * 4; ++k) differing += expected.bytes[k] != device.rgba8[k];
    for (size_t p = 0; p < n; ++p) covered += floats.rgba[p * 4 + 3] > 0.5f;
    EXPECT_EQ(differing, 0u) << "case " << i;
    EXPECT_GT(covered, n / 8) << i;  // the spheres are in the picture
    if (i == 1) {  // dither 1 reaches the empty pixels: no byte of them is 0 (min 10)
      EXPECT_EQ(std::count(device.rgba8.begin(), device.rgba8.end(), uint8_t(0)), 0) << i;
    }
    EXPECT_EQ(bytesOf(files[0]), bytesOf(files[1])) << "case " << i;
    // The bytes are for this display only.
    output::DisplaySpec rgb = c.spec;
    rgb.mode = "rgb";
    EXPECT_THROW(output::prepare(device, rgb), output::OutputError);
    output::DisplaySpec otherSeed = c.spec;  // nor the same display with another dither
    otherSeed.ditherSeed = 8;
    EXPECT_THROW(output::prepare(device, otherSeed), output::OutputError);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tessera
