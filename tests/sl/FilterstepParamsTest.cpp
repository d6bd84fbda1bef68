// filterstep() with its parameter list ("filter", "width"; RISpec 3.2 / PRMan), through
// tessera_shade on lavapipe: box against the box integral, the other filters against a
// numeric integral (Simpson) of their kernels computed here.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "compiler/shade/Shade.h"
#include "runtime/vk/testing/GpuTest.h"

using namespace tessera;
using tessera::vk::testing::GpuTest;

namespace {

// The filter kernels over the normalised support [-1, 1] (kernels/sl/README.md).
double kernel(const std::string& f, double x) {
  if (std::fabs(x) > 1) return 0;
  if (f == "box") return 0.5;
  if (f == "triangle") return 1 - std::fabs(x);
  if (f == "gaussian") return std::exp(-2 * x * x);
  double r = 2 * std::fabs(x), r2 = r * r;  // RiCatmullRomFilter at r = 2|x|
  return r < 1 ? 3 * r * r2 - 5 * r2 + 2 : -r * r2 + 5 * r2 - 8 * r + 4;
}

double simpson(const std::function<double(double)>& f, double a, double b) {
  if (b <= a) return 0;
  const int n = 4000;
  double h = (b - a) / n, s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}

// The fraction of the filter's weight over [c - h, c + h] at or above `edge`.
double reference(const std::string& f, double edge, double c, double h) {
  if (h <= 0) return c >= edge ? 1 : 0;
  auto k = [&](double x) { return kernel(f, x); };
  double lo = std::clamp((edge - c) / h, -1.0, 1.0);
  return simpson(k, lo, 1) / simpson(k, -1, 1);
}

shade::ShadeOptions source(const std::string& sl, int w, int h) {
  return shade::sourceOptions(sl, w, h, "filterstep.sl");
}

}  // namespace

class Filterstep : public GpuTest {};

TEST_F(Filterstep, ThreeArgumentFormWithEachFilter) {
  const int W = 33;
  for (std::string f : {"box", "triangle", "catmull-rom", "gaussian"}) {
    // s = x / 32; support [s - 0.1, s + 0.1], widened 1.5x by "width".
    auto o = source(
        "surface fs() {\n"
        "  Ci = color(filterstep(0.5, s - 0.1, s + 0.1, \"filter\", \"" +
            f +
            "\"),\n"
            "             filterstep(0.5, s - 0.1, s + 0.1, \"filter\", \"" +
            f + "\", \"width\", 1.5),\n             0);\n}\n",
        W, 1);
    auto r = shade::shade(ctx(), o);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_TRUE(r.warnings.empty()) << r.warnings;
    for (int x = 0; x < W; ++x) {
      double s = x / double(W - 1);
      EXPECT_NEAR(r.at("Ci", x, 0, 0), reference(f, 0.5, s, 0.1), 2e-4) << f << " x " << x;
      EXPECT_NEAR(r.at("Ci", x, 0, 1), reference(f, 0.5, s, 0.15), 2e-4) << f << " x " << x;
      if (f == "box") {  // the box integral itself
        EXPECT_NEAR(r.at("Ci", x, 0, 0), std::clamp((s + 0.1 - 0.5) / 0.2, 0.0, 1.0), 1e-5);
      }
    }
  }
}

TEST_F(Filterstep, TwoArgumentFormTakesItsWidthFromTheDerivatives) {
  // filterstep(edge, s, ...) filters over w * (|Du(s) du| + |Dv(s) dv|) = w * du for s = u.
  const int W = 41;
  const double du = 1.0 / (W - 1);
  for (std::string f : {"box", "gaussian", "triangle"}) {
    auto o = source(
        "surface fs() {\n"
        "  Ci = color(filterstep(0.5, s, \"filter\", \"" +
            f + "\", \"width\", 4), filterstep(0.5, s, \"filter\", \"" + f + "\"), 0);\n}\n",
        W, 2);
    auto r = shade::shade(ctx(), o);
    ASSERT_TRUE(r.ok) << r.error;
    for (int x = 0; x < W; ++x) {
      double s = x * du;
      EXPECT_NEAR(r.at("Ci", x, 0, 0), reference(f, 0.5, s, 2 * du), 2e-4) << f << " x " << x;
      EXPECT_NEAR(r.at("Ci", x, 0, 1), reference(f, 0.5, s, 0.5 * du), 2e-4) << f << " x " << x;
    }
  }
}

TEST_F(Filterstep, BadParameterListsAreErrors) {
  auto r =
      shade::shade(ctx(), source("surface fs() { Ci = filterstep(0.5, s, \"width\"); }", 2, 2));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("parameter \"width\" of filterstep() has no value"), std::string::npos)
      << r.error;
  r = shade::shade(ctx(),
                   source("surface fs() { Ci = filterstep(0.5, s, \"width\", \"x\"); }", 2, 2));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("\"width\" takes a float"), std::string::npos) << r.error;
  r = shade::shade(ctx(), source("surface fs() { Ci = filterstep(0.5, s, \"filter\", 2); }", 2, 2));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("\"filter\" takes a filter name"), std::string::npos) << r.error;
}
