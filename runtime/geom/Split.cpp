#include "runtime/geom/Split.h"

#include <algorithm>
#include <cmath>

namespace tessera::geom {
namespace {

constexpr int kNet = 5;  // net points per direction for bounds and size estimates

struct Work {
  uint32_t face;
  double u0, u1, v0, v1;
  int depth, eyeSplits;
};

// Largest scale factor of the linear part of m (bounds the growth of object-space lengths).
double maxScale(const Matrix& m) {
  double s = 0;
  for (int r = 0; r < 3; ++r)
    s = std::max(s, std::sqrt(m(r, 0) * m(r, 0) + m(r, 1) * m(r, 1) + m(r, 2) * m(r, 2)));
  return s;
}

struct Net {
  Vec3 p[kNet][kNet];  // [j][i], i along u
};

Net evalNet(const Primitive& prim, uint32_t face, double u0, double u1, double v0, double v1) {
  Net n;
  for (int j = 0; j < kNet; ++j)
    for (int i = 0; i < kNet; ++i)
      n.p[j][i] =
          prim.evalP(face, u0 + (u1 - u0) * i / (kNet - 1), v0 + (v1 - v0) * j / (kNet - 1));
  return n;
}

Bound boundOfNet(const Primitive& prim, const Net& n) {
  Bound b;
  double seg = 0;
  for (int j = 0; j < kNet; ++j)
    for (int i = 0; i < kNet; ++i) {
      b.add(n.p[j][i]);
      if (i + 1 < kNet) seg = std::max(seg, length(n.p[j][i + 1] - n.p[j][i]));
      if (j + 1 < kNet) seg = std::max(seg, length(n.p[j + 1][i] - n.p[j][i]));
    }
  // The surface bulges at most ~0.3 of a net segment between net points for the quadrics'
  // angular spans and cubic patches split this far; displacement adds its bound.
  double pad = 0.35 * seg;
  if (prim.attributes && prim.attributes->displacementBound > 0)
    pad += prim.attributes->displacementBound * maxScale(prim.objectToCamera);
  b.pad(pad + 1e-9 * (std::fabs(b.hi.z) + std::fabs(b.lo.z)));
  return b;
}

// Raster rectangle of a camera-space box (all of it in front of the eye for perspective).
void rasterRect(const state::Camera& cam, const Bound& b, double* x0, double* x1, double* y0,
                double* y1) {
  *x0 = *y0 = 1e300;
  *x1 = *y1 = -1e300;
  for (int k = 0; k < 8; ++k) {
    Vec3 c((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
    Vec3 r = cam.toRaster(c);
    *x0 = std::min(*x0, r.x);
    *x1 = std::max(*x1, r.x);
    *y0 = std::min(*y0, r.y);
    *y1 = std::max(*y1, r.y);
  }
}

// Micropolygons needed along u and v: the longest raster polyline of the net in each direction
// divided by the micropolygon side sqrt(ShadingRate).
void estimateRates(const state::Camera& cam, const Net& n, double side, double* mu, double* mv) {
  Vec3 r[kNet][kNet];
  for (int j = 0; j < kNet; ++j)
    for (int i = 0; i < kNet; ++i) r[j][i] = cam.toRaster(n.p[j][i]);
  double lu = 0, lv = 0;
  for (int j = 0; j < kNet; ++j) {
    double a = 0, b = 0;
    for (int i = 0; i + 1 < kNet; ++i) {
      a += std::hypot(r[j][i + 1].x - r[j][i].x, r[j][i + 1].y - r[j][i].y);
      b += std::hypot(r[i + 1][j].x - r[i][j].x, r[i + 1][j].y - r[i][j].y);
    }
    lu = std::max(lu, a);
    lv = std::max(lv, b);
  }
  *mu = lu / side;
  *mv = lv / side;
}

// Whether every point of the sub-patch faces away from the eye, for normals sign * (dPdu x dPdv)
// in camera space: the natural normals of a 5x5 net give a cone (axis, half-angle padded by the
// largest angle between neighbouring net normals, for the surface between net points); the
// patch faces away when every direction from the eye to its padded bound lies within 90
// degrees minus that half-angle of the axis. The set of such directions is a convex cone, so
// checking the bound's 8 corners covers the whole box.
bool facesAway(const Primitive& prim, const state::Camera& cam, const Bound& b, double u0,
               double u1, double v0, double v1, double sign) {
  Vec3 n[kNet][kNet];
  Vec3 axis(0, 0, 0);
  for (int j = 0; j < kNet; ++j)
    for (int i = 0; i < kNet; ++i) {
      double u = u0 + (u1 - u0) * i / (kNet - 1), v = v0 + (v1 - v0) * j / (kNet - 1);
      Vec3 P, du, dv, ng;
      double len = 0;
      // Where a derivative vanishes (poles, apex) the normal is the limit of its neighbours':
      // take it a little way into the patch, as the dice kernel does. The cone's padding by
      // the step between net normals covers the difference.
      for (int attempt = 0; attempt < 2; ++attempt) {
        double eu = attempt ? (u < 0.5 * (u0 + u1) ? 1 : -1) * 1e-3 * (u1 - u0) : 0;
        double ev = attempt ? (v < 0.5 * (v0 + v1) ? 1 : -1) * 1e-3 * (v1 - v0) : 0;
        evalQuadric(prim.quadric, prim.quadricParams, u + eu, v + ev, &P, &du, &dv);
        ng = cross(prim.objectToCamera.transformVector(du),
                   prim.objectToCamera.transformVector(dv)) *
             sign;
        len = length(ng);
        if (len > 1e-12 * (dot(du, du) + dot(dv, dv))) break;
      }
      // Collapsed edges: the normal is unknown there, so nothing is proven.
      if (!(len > 1e-12 * (dot(du, du) + dot(dv, dv)))) return false;
      n[j][i] = ng * (1.0 / len);
      axis = axis + n[j][i];
    }
  double al = length(axis);
  if (!(al > 1e-9)) return false;
  axis = axis * (1.0 / al);
  // The largest angles (axis to a normal, between neighbouring normals) as their cosines, the
  // smallest dot products: no acos per pair.
  double cosSpread = 1, cosStep = 1;
  auto cosine = [](const Vec3& a, const Vec3& c) { return std::clamp(dot(a, c), -1.0, 1.0); };
  for (int j = 0; j < kNet; ++j)
    for (int i = 0; i < kNet; ++i) {
      cosSpread = std::min(cosSpread, cosine(axis, n[j][i]));
      if (i + 1 < kNet) cosStep = std::min(cosStep, cosine(n[j][i], n[j][i + 1]));
      if (j + 1 < kNet) cosStep = std::min(cosStep, cosine(n[j][i], n[j + 1][i]));
    }
  // half = spread + step + 1e-3 radians must stay below 90 degrees; both angles are then
  // below 90 degrees (positive cosines), so cos(half) > 0 decides, and sin(half) follows from
  // the angle-sum formulas.
  if (!(cosSpread > 0 && cosStep > 0)) return false;
  const double sinSpread = std::sqrt(1 - cosSpread * cosSpread);
  const double sinStep = std::sqrt(1 - cosStep * cosStep);
  const double cosSum = cosSpread * cosStep - sinSpread * sinStep;
  const double sinSum = sinSpread * cosStep + cosSpread * sinStep;
  const double ce = std::cos(1e-3), se = std::sin(1e-3);
  if (!(cosSum * ce - sinSum * se > 0)) return false;
  double s = sinSum * ce + cosSum * se;  // sin(half)
  // Back-facing where the normal points along the view direction (away from the eye at the
  // origin, or along +z for an orthographic camera).
  if (cam.orthographic) return axis.z > s;
  for (int k = 0; k < 8; ++k) {
    Vec3 c((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
    if (!(dot(axis, c) > s * length(c))) return false;
  }
  return true;
}

// A full sphere or torus (a closed surface whose object-space dPdu x dPdv points outwards)
// with the eye outside the solid it bounds. There, every point whose outward normal faces away
// from the eye lies behind a front-facing point of the same surface: the ray from the eye
// leaves the solid there, so it entered it before.
bool closedWithEyeOutside(const Primitive& prim, const state::Camera& cam) {
  if (prim.family != Family::Quadric) return false;
  const auto& q = prim.quadricParams;
  Vec3 eye(0, 0, 0);
  if (!cam.orthographic) eye = prim.objectToCamera.inverse().transformPoint(Vec3(0, 0, 0));
  if (prim.quadric == QuadricType::Sphere) {
    double r = q[0];
    if (!(r > 0 && q[1] <= -r && q[2] >= r && q[3] >= 360)) return false;
    return cam.orthographic || length(eye) > r * (1 + 1e-3);
  }
  if (prim.quadric == QuadricType::Torus) {
    double R = q[0], r = q[1];
    if (!(r > 0 && R > r && q[3] - q[2] >= 360 && q[4] >= 360)) return false;
    double d = std::hypot(std::hypot(eye.x, eye.y) - R, eye.z);
    return cam.orthographic || d > r * (1 + 1e-3);
  }
  return false;
}

// Which facing proofs apply to a primitive, decided once per primitive: the normal sign for
// which facing away means culled, or 0 where that proof does not apply. Only undisplaced
// quadrics: one-sided (Sides 1) patches facing away under the hider's facing rule, and, on
// two-sided opaque closed surfaces seen from outside (Primitive::opaque: known before
// shading), patches whose outward normal faces away (hidden by the front). Not on one-sided
// ones: there the front is drawn only where the visible side is the outside, and then the
// one-sided proof is the same test; with the normals turned inward the front is not drawn and
// the inside of the back half is what shows (both proofs together culled all of it).
struct FacingCull {
  double oneSided = 0, closed = 0;
};

FacingCull facingCullOf(const Primitive& prim, const state::Camera& cam) {
  FacingCull c;
  if (prim.family != Family::Quadric || !prim.attributes || prim.attributes->displacement) return c;
  if (prim.attributes->sides == 1) c.oneSided = prim.flipNormals ? -1.0 : 1.0;
  if (prim.attributes->sides != 1 && prim.opaque && closedWithEyeOutside(prim, cam)) {
    // Outward in camera space: the object-space normal, flipped by a mirroring transform.
    const Matrix& m = prim.objectToCamera;
    double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                 m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                 m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
    c.closed = det < 0 ? -1.0 : 1.0;
  }
  return c;
}

// Whether the hider would drop, or never see, every micropolygon of the sub-patch.
bool provablyBackFacing(const Primitive& prim, const state::Camera& cam, const FacingCull& cull,
                        const Bound& b, double u0, double u1, double v0, double v1) {
  return (cull.oneSided != 0 && facesAway(prim, cam, b, u0, u1, v0, v1, cull.oneSided)) ||
         (cull.closed != 0 && facesAway(prim, cam, b, u0, u1, v0, v1, cull.closed));
}
}  // namespace

Bound boundPatch(const Primitive& prim, uint32_t face, double u0, double u1, double v0, double v1) {
  return boundOfNet(prim, evalNet(prim, face, u0, u1, v0, v1));
}

namespace {

void splitAdaptive(const Primitive& prim, uint32_t primIndex, uint32_t face,
                   const state::Camera& cam, const FacingCull& cull, const SplitOptions& opt,
                   std::vector<GridDesc>* out, SplitStats* stats) {
  double rate = prim.attributes ? prim.attributes->shadingRate : 1.0;
  double side = std::sqrt(std::max(rate, 1e-4));
  double wx0 = cam.cropX0 - opt.cullMargin, wx1 = cam.cropX1 + opt.cullMargin;
  double wy0 = cam.cropY0 - opt.cullMargin, wy1 = cam.cropY1 + opt.cullMargin;
  uint32_t maxPts = opt.maxGridPoints;
  // Largest segment count along one side that still fits with 1 segment on the other.
  uint32_t maxSide = maxPts / 2 - 1;

  std::vector<Work> stack;
  stack.push_back({face, 0, 1, 0, 1, 0, 0});
  while (!stack.empty()) {
    Work w = stack.back();
    stack.pop_back();
    Net net = evalNet(prim, w.face, w.u0, w.u1, w.v0, w.v1);
    Bound b = boundOfNet(prim, net);
    if (b.hi.z < cam.nearClip || b.lo.z > cam.farClip) {
      ++stats->culled;
      continue;
    }
    auto splitHalf = [&](bool alongU, bool eye) {
      ++stats->splits;
      Work a = w, c = w;
      a.depth = c.depth = w.depth + 1;
      if (eye) a.eyeSplits = c.eyeSplits = w.eyeSplits + 1;
      if (alongU) {
        double m = 0.5 * (w.u0 + w.u1);
        a.u1 = m;
        c.u0 = m;
      } else {
        double m = 0.5 * (w.v0 + w.v1);
        a.v1 = m;
        c.v0 = m;
      }
      stack.push_back(a);
      stack.push_back(c);
    };
    if (!cam.orthographic && b.lo.z < cam.nearClip) {
      // Crosses the near (eye) plane: cannot be projected; split until the pieces are in front
      // or behind, up to the eye-split limit, then give up on what still crosses.
      if (w.eyeSplits >= opt.maxEyeSplits) {
        ++stats->eyeSplitDiscarded;
        continue;
      }
      splitHalf((w.u1 - w.u0) >= (w.v1 - w.v0), true);
      continue;
    }
    double x0, x1, y0, y1;
    rasterRect(cam, b, &x0, &x1, &y0, &y1);
    if (x1 < wx0 || x0 > wx1 || y1 < wy0 || y0 > wy1) {
      ++stats->culled;
      continue;
    }
    if (provablyBackFacing(prim, cam, cull, b, w.u0, w.u1, w.v0, w.v1)) {
      ++stats->culled;
      ++stats->backFacing;
      continue;
    }
    double mu, mv;
    estimateRates(cam, net, side, &mu, &mv);
    uint32_t su = uint32_t(std::clamp(std::ceil(mu - 1e-6), 1.0, 1e9));
    uint32_t sv = uint32_t(std::clamp(std::ceil(mv - 1e-6), 1.0, 1e9));
    if ((su + 1) * (sv + 1) <= maxPts && su <= maxSide && sv <= maxSide) {
      out->push_back(
          {primIndex, w.face, float(w.u0), float(w.u1), float(w.v0), float(w.v1), su + 1, sv + 1});
      continue;
    }
    if (w.depth >= opt.maxSplitDepth) {
      // Too deep to split further (degenerate estimate): dice at the largest grid.
      uint32_t n = 1;
      while ((n + 2) * (n + 2) <= maxPts) ++n;
      out->push_back(
          {primIndex, w.face, float(w.u0), float(w.u1), float(w.v0), float(w.v1), n + 1, n + 1});
      continue;
    }
    splitHalf(su >= sv, false);
  }
}

// The fewest tiles along u and v for a quadric whose back-facing tiles may be culled: at most
// 90 degrees of sweep, and 45 of latitude (sphere) or of the tube's angle (torus), where the
// normal-cone test (facesAway) proves a back tile that does not reach the silhouette. Measured
// on the 400-sphere bench: 90 x 45 culls a fifth of each sphere's tiles; 45 x 30 culled more
// but made 2.5 times the grids and the frame 30% slower.
void minCullTiles(const Primitive& prim, uint32_t* ku, uint32_t* kv) {
  if (prim.family != Family::Quadric) return;
  constexpr double kSweep = 90, kBend = 45;  // degrees per tile
  const auto& q = prim.quadricParams;
  auto tiles = [](double degrees, double most) {
    return uint32_t(std::clamp(std::ceil(std::fabs(degrees) / most - 1e-9), 1.0, 64.0));
  };
  switch (prim.quadric) {
    case QuadricType::Sphere: {
      double r = q[0];
      if (!(r > 0)) return;
      double lat0 = std::asin(std::clamp(q[1] / r, -1.0, 1.0));
      double lat1 = std::asin(std::clamp(q[2] / r, -1.0, 1.0));
      *ku = tiles(q[3], kSweep);
      *kv = tiles((lat1 - lat0) * 180 / M_PI, kBend);
      return;
    }
    case QuadricType::Torus:
      *ku = tiles(q[4], kSweep);
      *kv = tiles(q[3] - q[2], kBend);
      return;
    case QuadricType::Cylinder:
    case QuadricType::Paraboloid:
      *ku = tiles(q[3], kSweep);
      return;
    case QuadricType::Cone:
    case QuadricType::Disk:
      *ku = tiles(q[2], kSweep);
      return;
    case QuadricType::Hyperboloid:
      *ku = tiles(q[6], kSweep);
      return;
  }
}

// An interval of a face's parameter range along one direction and its micropolygon count.
struct DiceBand {
  double t0, t1;
  uint32_t count;
};

// Cuts [0, 1] into bands of at most `most` micropolygons and at most `widest` of parameter,
// each as wide as those allow. density[k]: micropolygons per unit of lattice segment k (of
// density.size() equal segments), the most its measure (edge length or area) asks for anywhere
// along it. A band's count is its densest segment's density times its width: dicing it evenly
// then keeps every micropolygon of the band within that measure (up to the lattice's
// resolution).
std::vector<DiceBand> diceBands(const std::vector<double>& density, uint32_t most, double widest) {
  std::vector<DiceBand> bands;
  const double n = double(density.size());
  const double widestSegs = std::max(widest * n, 1e-9);
  double start = 0, densest = 0;
  auto close = [&](double end) {
    uint32_t c = uint32_t(std::clamp(std::ceil(densest * (end - start) - 1e-6), 1.0, double(most)));
    bands.push_back({start / n, end / n, c});
    start = end;
  };
  for (size_t k = 0; k < density.size(); ++k) {
    densest = std::max(densest, density[k]);
    for (;;) {
      double end = start + std::min(double(most) / std::max(densest, 1e-12), widestSegs);
      if (end >= double(k + 1) - 1e-9) break;
      close(end);
      densest = density[k];  // the next band starts inside segment k
    }
  }
  close(n);
  bands.back().t1 = 1.0;
  return bands;
}

// Crack-free dicing of a whole face into columns (intervals of u) and rows (intervals of v):
// every grid of a column has the column's u range and vertex count along u, every grid of a
// row the row's along v, so grids that meet share their edge's parameters and vertex counts,
// hence their edge vertices bit for bit. Each column is as wide as its micropolygons allow,
// its count along u set by the densest raster spacing found in it over the whole face (a
// lattice of raster positions); rows likewise along v. So no micropolygon edge is longer than
// sqrt(ShadingRate) where the face is seen square on, and foreshortened parts get fewer
// micropolygons. (One rate for the whole face, its longest raster polyline divided evenly, gave
// the micropolygons of a sphere's middle pi/2 pixels a side and slivers at its rim.) Returns
// false when the face cannot be measured (it crosses the eye plane).
bool splitUniform(const Primitive& prim, uint32_t primIndex, uint32_t face,
                  const state::Camera& cam, const FacingCull& cull, const SplitOptions& opt,
                  std::vector<GridDesc>* out, SplitStats* stats) {
  constexpr int n = 9;
  Vec3 r[n][n];
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Vec3 p = prim.evalP(face, double(i) / (n - 1), double(j) / (n - 1));
      if (!cam.orthographic && p.z < cam.nearClip) return false;
      r[j][i] = cam.toRaster(p);
    }
  // Longest raster polyline of the net along u and along v (the adaptive split's estimate,
  // over the whole face): the size of the face, for the limits below and the lattice.
  double lu = 0, lv = 0;
  for (int j = 0; j < n; ++j) {
    double a = 0, b = 0;
    for (int i = 0; i + 1 < n; ++i) {
      a += std::hypot(r[j][i + 1].x - r[j][i].x, r[j][i + 1].y - r[j][i].y);
      b += std::hypot(r[i + 1][j].x - r[i][j].x, r[i + 1][j].y - r[i][j].y);
    }
    lu = std::max(lu, a);
    lv = std::max(lv, b);
  }
  double rate = prim.attributes ? prim.attributes->shadingRate : 1.0;
  double side = std::sqrt(std::max(rate, 1e-4));
  double su = std::max(1.0, std::ceil(lu / side)), sv = std::max(1.0, std::ceil(lv / side));
  if (su * sv > 4e6) return false;  // absurd (near the eye): let the adaptive split decide
  // Where back-facing tiles can be culled, tiles small enough in angle for the normal-cone test
  // to prove it of most of the back (a tile spanning pole to equator never is): a small sphere
  // fitted into its fewest tiles had its whole back diced and shaded (about 14 tiles, one
  // culled).
  uint32_t kuMin = 1, kvMin = 1;
  if (cull.oneSided != 0 || cull.closed != 0) minCullTiles(prim, &kuMin, &kvMin);
  // ... but not into grids below about 8 x 8 micropolygons: a grid costs more than its points
  // on every pass, and tiny primitives gain nothing from culling.
  while ((kuMin > 1 || kvMin > 1) && (su / kuMin) * (sv / kvMin) < 64) {
    if (kuMin >= kvMin)
      --kuMin;
    else
      --kvMin;
  }
  // Lattice of raster positions, a segment about 4 micropolygons long (a band's densest spacing
  // is measured at this resolution: 6 let a small sphere's edges reach 1.055 pixels, 4 keeps
  // them within 1.01), 8 to 256 segments a side.
  const int mu = int(std::clamp(std::ceil(su / 4), 8.0, 256.0)) + 1;
  const int mv = int(std::clamp(std::ceil(sv / 4), 8.0, 256.0)) + 1;
  std::vector<Vec3> lat(size_t(mu) * mv);
  for (int j = 0; j < mv; ++j)
    for (int i = 0; i < mu; ++i) {
      Vec3 p = prim.evalP(face, double(i) / (mu - 1), double(j) / (mv - 1));
      if (!cam.orthographic && p.z < cam.nearClip) return false;
      lat[size_t(j) * mu + i] = cam.toRaster(p);
    }
  auto at = [&](int i, int j) { return lat[size_t(j) * mu + i]; };
  std::vector<double> densityU(size_t(mu - 1), 0.0), densityV(size_t(mv - 1), 0.0);
  for (int j = 0; j < mv; ++j)
    for (int i = 0; i < mu; ++i) {
      if (i + 1 < mu) {
        Vec3 a = at(i, j), b = at(i + 1, j);
        densityU[size_t(i)] =
            std::max(densityU[size_t(i)], std::hypot(b.x - a.x, b.y - a.y) / side);
      }
      if (j + 1 < mv) {
        Vec3 a = at(i, j), b = at(i, j + 1);
        densityV[size_t(j)] =
            std::max(densityV[size_t(j)], std::hypot(b.x - a.x, b.y - a.y) / side);
      }
    }
  // Grids of up to (most + 1)^2 vertices, or longer in one direction where the other's bands
  // come out shorter (below).
  const uint32_t maxPts = opt.maxGridPoints;
  uint32_t most = 1;
  while ((most + 2) * (most + 2) <= maxPts) ++most;
  // One direction ("A") by edge length, the other ("B") by area: ShadingRate is an area, so a
  // band along B needs only as many micropolygons as keep every micropolygon's raster area (the
  // parallelogram of its A and B steps, at the A bands' steps) within it, and its B edges
  // within kStretch times sqrt(ShadingRate). Where A is foreshortened (a sphere's rim, its
  // poles) micropolygons stay longer and thin instead of being diced along B as finely as the
  // middle needs. (A stretch of 2 left too coarse a spotlight's cone edge on a sphere's rim for
  // RenderTest's per-pixel reference; 1.5 keeps it and the bench sphere at 0.93 of the points
  // one rate per face gave, whose middle had micropolygons of 2.5 pixels.) Both assignments of
  // u and v are planned and the one with fewer points kept (off-axis spheres differ).
  constexpr double kStretch = 1.5;
  struct Plan {
    std::vector<DiceBand> cols, rows;
    double points = 0;
  };
  auto longest = [](const std::vector<DiceBand>& bands) {
    uint32_t m = 1;
    for (const DiceBand& b : bands) m = std::max(m, b.count);
    return m;
  };
  auto plan = [&](bool vByEdge) {
    const int na = vByEdge ? mv : mu, nb = vByEdge ? mu : mv;
    auto ab = [&](int a, int b) { return vByEdge ? at(b, a) : at(a, b); };
    const std::vector<double>& densityA = vByEdge ? densityV : densityU;
    const std::vector<double>& densityB = vByEdge ? densityU : densityV;
    const double widestA = 1.0 / (vByEdge ? kvMin : kuMin),
                 widestB = 1.0 / (vByEdge ? kuMin : kvMin);
    auto bandsB = [&](const std::vector<DiceBand>& bandsA) {
      std::vector<double> step(size_t(na - 1), 0.0);  // A step over each lattice segment
      for (const DiceBand& c : bandsA) {
        const double a = c.t0 * (na - 1), b = c.t1 * (na - 1), st = (b - a) / c.count;
        for (int k = std::max(0, int(std::floor(a))); k < std::min(na - 1, int(std::ceil(b))); ++k)
          step[size_t(k)] = std::max(step[size_t(k)], st);
      }
      std::vector<double> density(densityB.size(), 0.0);
      for (int j = 0; j + 1 < nb; ++j)
        for (int i = 0; i + 1 < na; ++i) {
          Vec3 p = ab(i, j), pa = ab(i + 1, j), pb = ab(i, j + 1), q = ab(i + 1, j + 1);
          // Raster area of a micropolygon at the A band's step and one lattice segment along
          // B, in ShadingRates (the larger of the parallelograms at the cell's two opposite
          // corners): the B band's count per segment that brings it down to one.
          double a0 = std::fabs((pa.x - p.x) * (pb.y - p.y) - (pa.y - p.y) * (pb.x - p.x));
          double a1 = std::fabs((q.x - pb.x) * (q.y - pa.y) - (q.y - pb.y) * (q.x - pa.x));
          density[size_t(j)] =
              std::max(density[size_t(j)], std::max(a0, a1) * step[size_t(i)] / (side * side));
        }
      for (size_t j = 0; j < densityB.size(); ++j)
        density[j] = std::max(density[j], densityB[j] / kStretch);
      return diceBands(density, std::min(maxPts / (longest(bandsA) + 1) - 1, maxPts / 2 - 1),
                       widestB);
    };
    // A bands of at most `most` a grid; where the B bands come out shorter, longer A bands fill
    // the grids better (fewer, fuller grids) when they make fewer tiles.
    std::vector<DiceBand> a = diceBands(densityA, most, widestA), b = bandsB(a);
    const uint32_t aMost = std::min(maxPts / (longest(b) + 1) - 1, maxPts / 2 - 1);
    if (aMost > most) {
      std::vector<DiceBand> wideA = diceBands(densityA, aMost, widestA), wideB = bandsB(wideA);
      if ((longest(wideA) + 1) * (longest(wideB) + 1) <= maxPts &&
          wideA.size() * wideB.size() < a.size() * b.size()) {
        a = std::move(wideA);
        b = std::move(wideB);
      }
    }
    Plan r;
    double pa = 0, pb = 0;
    for (const DiceBand& x : a) pa += x.count + 1;
    for (const DiceBand& x : b) pb += x.count + 1;
    r.points = pa * pb;
    r.cols = vByEdge ? std::move(b) : std::move(a);
    r.rows = vByEdge ? std::move(a) : std::move(b);
    return r;
  };
  Plan chosen = plan(false), other = plan(true);
  if (other.points < chosen.points) chosen = std::move(other);
  std::vector<DiceBand>& cols = chosen.cols;
  std::vector<DiceBand>& rows = chosen.rows;
  if (double(cols.size()) * double(rows.size()) > 1e6) return false;
  double wx0 = cam.cropX0 - opt.cullMargin, wx1 = cam.cropX1 + opt.cullMargin;
  double wy0 = cam.cropY0 - opt.cullMargin, wy1 = cam.cropY1 + opt.cullMargin;
  for (const DiceBand& row : rows)
    for (const DiceBand& col : cols) {
      // Parameters as the grid records store them: both neighbours of an edge round the same
      // double to the same float.
      float u0 = float(col.t0), u1 = float(col.t1), v0 = float(row.t0), v1 = float(row.t1);
      Bound bd = boundPatch(prim, face, u0, u1, v0, v1);
      if (bd.hi.z < cam.nearClip || bd.lo.z > cam.farClip) {
        ++stats->culled;
        continue;
      }
      if (!cam.orthographic && bd.lo.z < cam.nearClip) return false;
      double x0, x1, y0, y1;
      rasterRect(cam, bd, &x0, &x1, &y0, &y1);
      if (x1 < wx0 || x0 > wx1 || y1 < wy0 || y0 > wy1) {
        ++stats->culled;
        continue;
      }
      if (provablyBackFacing(prim, cam, cull, bd, u0, u1, v0, v1)) {
        ++stats->culled;
        ++stats->backFacing;
        continue;
      }
      out->push_back({primIndex, face, u0, u1, v0, v1, col.count + 1, row.count + 1,
                      int8_t(cull.closed > 0   ? 1
                             : cull.closed < 0 ? -1
                                               : 0)});
    }
  return true;
}

}  // namespace

void splitPrimitive(const Primitive& prim, uint32_t primIndex, const state::Camera& cam,
                    const SplitOptions& opt, std::vector<GridDesc>* out, SplitStats* stats) {
  std::vector<GridDesc> adaptive, uniform;
  const FacingCull cull = facingCullOf(prim, cam);
  for (uint32_t f = 0; f < prim.numFaces; ++f) {
    adaptive.clear();
    uniform.clear();
    SplitStats sa, su;
    splitAdaptive(prim, primIndex, f, cam, cull, opt, &adaptive, &sa);
    // Planar faces (polygons) have straight grid edges: their T-junctions cannot open cracks.
    bool curved = prim.family != Family::Bilinear;
    bool useUniform = false;
    if (opt.crackFree && curved &&
        splitUniform(prim, primIndex, f, cam, cull, opt, &uniform, &su)) {
      uint64_t pa = 0, pu = 0;
      for (const GridDesc& g : adaptive) pa += g.nu * g.nv;
      for (const GridDesc& g : uniform) pu += g.nu * g.nv;
      useUniform = pu <= uint64_t(opt.crackFreeCostLimit * double(std::max<uint64_t>(pa, 1)));
    }
    const std::vector<GridDesc>& chosen = useUniform ? uniform : adaptive;
    const SplitStats& cs = useUniform ? su : sa;
    stats->culled += cs.culled;
    stats->eyeSplitDiscarded += cs.eyeSplitDiscarded;
    stats->splits += cs.splits;
    stats->backFacing += cs.backFacing;
    for (const GridDesc& g : chosen) {
      out->push_back(g);
      ++stats->grids;
      stats->gridPoints += g.nu * g.nv;
    }
  }
}

}  // namespace tessera::geom
