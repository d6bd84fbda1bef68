#include "runtime/geom/Primitive.h"

#include "tessera/rib/Declarations.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace tessera::geom {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<float> numbers(const rib::Request& r) {
  std::vector<float> out;
  for (const rib::Arg& a : r.args) {
    if (a.kind == rib::Arg::Kind::Float)
      out.push_back(a.f);
    else if (a.kind == rib::Arg::Kind::Int)
      out.push_back(float(a.i));
    else if (a.kind == rib::Arg::Kind::FloatArray)
      out.insert(out.end(), a.fa.begin(), a.fa.end());
    else if (a.kind == rib::Arg::Kind::IntArray)
      for (int v : a.ia) out.push_back(float(v));
  }
  return out;
}

std::vector<int> intArray(const rib::Arg& a) {
  if (a.kind == rib::Arg::Kind::IntArray) return a.ia;
  std::vector<int> out;
  if (a.kind == rib::Arg::Kind::FloatArray)
    for (float f : a.fa) out.push_back(int(f));
  else if (a.kind == rib::Arg::Kind::Int)
    out.push_back(a.i);
  else if (a.kind == rib::Arg::Kind::Float)
    out.push_back(int(a.f));
  return out;
}

const char* storageName(rib::StorageClass c) {
  switch (c) {
    case rib::StorageClass::Constant:
      return "constant";
    case rib::StorageClass::Uniform:
      return "uniform";
    case rib::StorageClass::Varying:
      return "varying";
    case rib::StorageClass::Vertex:
      return "vertex";
    case rib::StorageClass::FaceVarying:
      return "facevarying";
  }
  return "?";
}

int floatsPerElement(const rib::Declaration& d) {
  switch (d.type) {
    case rib::ParamType::Point:
    case rib::ParamType::Vector:
    case rib::ParamType::Normal:
      return 3;
    case rib::ParamType::Color:
      return d.colorComponents;
    case rib::ParamType::HPoint:
      return 4;
    case rib::ParamType::Matrix:
      return 16;
    default:
      return 1;
  }
}

// Value counts of each storage class for a primitive (RISpec table 5.1).
struct Counts {
  size_t uniform = 1, varying = 4, vertex = 4;
};

// Turns the request's parameter list into primitive variables with values in camera space.
bool collectPrimvars(const rib::Request& r, const Counts& counts, const Matrix& toCamera,
                     Primitive* prim, std::string* error) {
  for (const rib::Param& p : r.params) {
    if (p.name == "P" || p.name == "Pw" || p.name == "Pz") continue;
    PrimVar v;
    v.name = p.name;
    v.decl = p.decl;
    int per = floatsPerElement(p.decl) * std::max(1, p.decl.arraySize);
    size_t n = 1;
    switch (p.decl.storage) {
      case rib::StorageClass::Constant:
        v.interp = Interp::Constant;
        n = 1;
        break;
      case rib::StorageClass::Uniform:
        v.interp = Interp::Uniform;
        n = counts.uniform;
        break;
      case rib::StorageClass::Varying:
        v.interp = Interp::Varying;
        n = counts.varying;
        break;
      case rib::StorageClass::Vertex:
        v.interp = Interp::Vertex;
        n = counts.vertex;
        break;
      case rib::StorageClass::FaceVarying:
        // Not supported yet: facevarying data is dropped rather than misread.
        continue;
    }
    v.components = per;
    if (p.decl.type == rib::ParamType::String) {
      if (p.strings.size() != n * std::max(1, p.decl.arraySize)) {
        *error = r.name + ": parameter \"" + p.name + "\" (" + storageName(p.decl.storage) +
                 " string) needs " + std::to_string(n) + " values, got " +
                 std::to_string(p.strings.size());
        return false;
      }
      v.strings = p.strings;
      prim->primvars.push_back(std::move(v));
      continue;
    }
    std::vector<float> vals = p.floats;
    if (vals.empty() && !p.ints.empty())
      for (int i : p.ints) vals.push_back(float(i));
    if (vals.size() != n * size_t(per)) {
      *error = r.name + ": parameter \"" + p.name + "\" (" + storageName(p.decl.storage) + " " +
               rib::toString(p.decl.type) + ") needs " + std::to_string(n * per) + " values, got " +
               std::to_string(vals.size());
      return false;
    }
    // Geometric types are stored in camera space (shading happens there).
    if (auto g = state::geometric(p.decl.type))
      toCamera.transformTriples(*g, vals.data(), vals.size() / 3);
    if (p.decl.type == rib::ParamType::HPoint) {
      // An hpoint transforms as a homogeneous point and divides by w: it reaches shaders as a
      // camera-space point (SL has no hpoint type).
      std::vector<float> pts;
      for (size_t e = 0; e + 4 <= vals.size(); e += 4) {
        const float* f = vals.data() + e;
        const auto& m = toCamera.m;
        double h[4];
        for (int c = 0; c < 4; ++c)
          h[c] = f[0] * m[c] + f[1] * m[4 + c] + f[2] * m[8 + c] + f[3] * m[12 + c];
        double w = h[3] != 0 ? h[3] : 1;
        pts.insert(pts.end(), {float(h[0] / w), float(h[1] / w), float(h[2] / w)});
      }
      vals = std::move(pts);
      v.decl.type = rib::ParamType::Point;
      v.components = 3 * std::max(1, p.decl.arraySize);
    }
    v.values = std::move(vals);
    if (v.name == "N" && v.interp != Interp::Constant && v.interp != Interp::Uniform)
      prim->hasN = true;
    prim->primvars.push_back(std::move(v));
  }
  return true;
}

// Camera-space control vertices from "P", "Pw" or "Pz".
bool readP(const rib::Request& r, const Matrix& toCamera, size_t expected, bool allowPz,
           int pzWidth, std::vector<Vec3>* out, std::string* error) {
  const rib::Param* P = nullptr;
  int per = 3;
  for (const rib::Param& p : r.params) {
    if (p.name == "P")
      P = &p, per = 3;
    else if (p.name == "Pw")
      P = &p, per = 4;
    else if (p.name == "Pz" && allowPz)
      P = &p, per = 1;
  }
  if (!P) {
    *error = r.name + " needs a \"P\" parameter";
    return false;
  }
  if (expected && P->floats.size() != expected * per) {
    *error = r.name + ": \"" + P->name + "\" needs " + std::to_string(expected * per) +
             " values, got " + std::to_string(P->floats.size());
    return false;
  }
  if (P->floats.size() % per || P->floats.empty()) {
    *error = r.name + ": \"" + P->name + "\" has " + std::to_string(P->floats.size()) +
             " values, not a multiple of " + std::to_string(per);
    return false;
  }
  size_t n = P->floats.size() / per;
  out->resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float* f = P->floats.data() + i * per;
    Vec3 p;
    if (per == 3)
      p = Vec3(f[0], f[1], f[2]);
    else if (per == 4)
      p = f[3] != 0 ? Vec3(f[0] / f[3], f[1] / f[3], f[2] / f[3]) : Vec3(f[0], f[1], f[2]);
    else {
      int w = std::max(1, pzWidth);
      double denom = std::max(1, w - 1);
      p = Vec3((i % w) / denom, (i / w) / denom, f[0]);
    }
    (*out)[i] = toCamera.transformPoint(p);
  }
  return true;
}

// Adds the faces of one convex polygon given by vertex indices: quads in a fan, then a
// trailing triangle (a degenerate bilinear patch whose last two corners coincide).
void addConvexPolygon(const std::vector<uint32_t>& v, uint32_t uniformIndex, Primitive* prim) {
  auto quad = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    // Perimeter order a b c d -> patch corners (0,0)=a (1,0)=b (1,1)=c (0,1)=d.
    prim->faces.insert(prim->faces.end(), {a, b, d, c, uniformIndex});
  };
  size_t n = v.size();
  if (n == 3) {
    prim->faces.insert(prim->faces.end(), {v[0], v[1], v[2], v[2], uniformIndex});
    return;
  }
  size_t i = 1;
  for (; i + 2 < n; i += 2) quad(v[0], v[i], v[i + 1], v[i + 2]);
  if (i + 1 < n)
    prim->faces.insert(prim->faces.end(), {v[0], v[i], v[i + 1], v[i + 1], uniformIndex});
}

}  // namespace

const char* familyKernel(Family f) {
  switch (f) {
    case Family::Quadric:
      return "dice/quadric.comp";
    case Family::Bilinear:
      return "dice/bilinear.comp";
    case Family::Bicubic:
      return "dice/bicubic.comp";
  }
  return "";
}

const PrimVar* Primitive::primvar(const std::string& name) const {
  for (const PrimVar& p : primvars)
    if (p.name == name) return &p;
  return nullptr;
}

namespace {
// cos and sin of an angle, remembered per thread in a small direct-mapped table: the split
// evaluates nets of 5 x 5 points (and the facing test the same points again), so most angles
// repeat; sin and cos were most of its cost. Same values as computing them.
void cosSin(double a, double* c, double* s) {
  struct Entry {
    double angle = NAN, c = 0, s = 0;
  };
  thread_local Entry table[32];
  uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  Entry& e = table[(bits * 0x9E3779B97F4A7C15ull) >> 59];
  if (!(e.angle == a)) e = {a, std::cos(a), std::sin(a)};
  *c = e.c;
  *s = e.s;
}
}  // namespace

void evalQuadric(QuadricType type, const std::array<float, 8>& q, double u, double v, Vec3* P,
                 Vec3* dPdu, Vec3* dPdv) {
  auto thetaOf = [&](int i) { return q[i] * kDeg; };
  double tmax = 0, th = 0, c = 1, s = 0;
  auto setTheta = [&](double thetaMax) {
    tmax = thetaMax;
    th = u * tmax;
    cosSin(th, &c, &s);
  };
  switch (type) {
    case QuadricType::Sphere: {
      double r = q[0];
      setTheta(thetaOf(3));
      auto phiOf = [&](double z) {
        double a = r != 0 ? std::clamp(z / r, -1.0, 1.0) : 0;
        return std::asin(a);
      };
      // The latitude range depends on the parameters only: kept from the previous call (the
      // split evaluates one sphere's nets hundreds of times in a row; two asin a point were a
      // third of its cost). NaN parameters never match, so they are recomputed.
      thread_local float lastR = NAN, lastZ0 = NAN, lastZ1 = NAN;
      thread_local double lastP0 = 0, lastP1 = 0;
      if (!(q[0] == lastR && q[1] == lastZ0 && q[2] == lastZ1)) {
        lastR = q[0];
        lastZ0 = q[1];
        lastZ1 = q[2];
        lastP0 = phiOf(q[1]);
        lastP1 = phiOf(q[2]);
      }
      double p0 = lastP0, p1 = lastP1, dphi = p1 - p0, ph = p0 + v * dphi, cp, sp;
      cosSin(ph, &cp, &sp);
      *P = {r * c * cp, r * s * cp, r * sp};
      *dPdu = {-tmax * r * s * cp, tmax * r * c * cp, 0};
      *dPdv = {-dphi * r * c * sp, -dphi * r * s * sp, dphi * r * cp};
      break;
    }
    case QuadricType::Cylinder: {
      double r = q[0], z0 = q[1], z1 = q[2];
      setTheta(thetaOf(3));
      *P = {r * c, r * s, z0 + v * (z1 - z0)};
      *dPdu = {-tmax * r * s, tmax * r * c, 0};
      *dPdv = {0, 0, z1 - z0};
      break;
    }
    case QuadricType::Cone: {
      double h = q[0], r = q[1];
      setTheta(thetaOf(2));
      *P = {r * (1 - v) * c, r * (1 - v) * s, v * h};
      *dPdu = {-tmax * r * (1 - v) * s, tmax * r * (1 - v) * c, 0};
      *dPdv = {-r * c, -r * s, h};
      break;
    }
    case QuadricType::Disk: {
      double h = q[0], r = q[1];
      setTheta(thetaOf(2));
      *P = {r * (1 - v) * c, r * (1 - v) * s, h};
      *dPdu = {-tmax * r * (1 - v) * s, tmax * r * (1 - v) * c, 0};
      *dPdv = {-r * c, -r * s, 0};
      break;
    }
    case QuadricType::Paraboloid: {
      double rmax = q[0], z0 = q[1], z1 = q[2];
      setTheta(thetaOf(3));
      double z = z0 + v * (z1 - z0);
      double zr = z1 != 0 ? std::max(z / z1, 0.0) : 0;
      double r = rmax * std::sqrt(zr);
      double dr = z1 != 0 && zr > 1e-12 ? rmax * 0.5 / std::sqrt(zr) * (z1 - z0) / z1 : 0;
      *P = {r * c, r * s, z};
      *dPdu = {-tmax * r * s, tmax * r * c, 0};
      *dPdv = {dr * c, dr * s, z1 - z0};
      break;
    }
    case QuadricType::Hyperboloid: {
      setTheta(thetaOf(6));
      Vec3 p1(q[0], q[1], q[2]), p2(q[3], q[4], q[5]), d = p2 - p1;
      Vec3 pv = p1 + d * v;
      *P = {pv.x * c - pv.y * s, pv.x * s + pv.y * c, pv.z};
      *dPdu = {-tmax * P->y, tmax * P->x, 0};
      *dPdv = {d.x * c - d.y * s, d.x * s + d.y * c, d.z};
      break;
    }
    case QuadricType::Torus: {
      double R = q[0], r = q[1], p0 = q[2] * kDeg, p1 = q[3] * kDeg, dphi = p1 - p0;
      setTheta(thetaOf(4));
      double ph = p0 + v * dphi, cp, sp;
      cosSin(ph, &cp, &sp);
      double rr = R + r * cp;
      *P = {rr * c, rr * s, r * sp};
      *dPdu = {-tmax * rr * s, tmax * rr * c, 0};
      *dPdv = {-dphi * r * sp * c, -dphi * r * sp * s, dphi * r * cp};
      break;
    }
  }
}

static void bicubicWeights(const std::array<float, 16>& M, double t, double w[4]) {
  double T[4] = {t * t * t, t * t, t, 1};
  for (int j = 0; j < 4; ++j) {
    w[j] = 0;
    for (int i = 0; i < 4; ++i) w[j] += T[i] * M[i * 4 + j];
  }
}

Vec3 Primitive::evalP(uint32_t face, double u, double v) const {
  switch (family) {
    case Family::Quadric: {
      Vec3 p, du, dv;
      evalQuadric(quadric, quadricParams, u, v, &p, &du, &dv);
      return objectToCamera.transformPoint(p);
    }
    case Family::Bilinear: {
      const uint32_t* f = faces.data() + face * kBilinearFaceWords;
      return P[f[0]] * ((1 - u) * (1 - v)) + P[f[1]] * (u * (1 - v)) + P[f[2]] * ((1 - u) * v) +
             P[f[3]] * (u * v);
    }
    case Family::Bicubic: {
      const uint32_t* f = faces.data() + face * kBicubicFaceWords;
      double wu[4], wv[4];
      bicubicWeights(ubasis, u, wu);
      bicubicWeights(vbasis, v, wv);
      Vec3 p;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) p = p + P[f[j * 4 + i]] * (wu[i] * wv[j]);
      return p;
    }
  }
  return {};
}

bool buildPrimitives(const state::GeometryItem& item, std::vector<Primitive>* out,
                     std::string* error) {
  const rib::Request& r = item.request;
  Primitive prim;
  prim.attributes = item.attributes;
  prim.flipNormals = item.attributes->orientationRH;
  prim.loc = r.loc;
  prim.requestName = r.name;
  prim.objectToCamera = item.objectToCamera;
  std::vector<float> v = numbers(r);
  const Matrix& M = item.objectToCamera;

  auto quadric = [&](QuadricType t, size_t count) {
    if (v.size() < count) {
      *error = r.name + " expects " + std::to_string(count) + " numbers, got " +
               std::to_string(v.size());
      return false;
    }
    prim.family = Family::Quadric;
    prim.quadric = t;
    for (size_t i = 0; i < count && i < 8; ++i) prim.quadricParams[i] = v[i];
    // One implicit face so varying primvars (4 corner values) use the common path.
    prim.faces = {0, 1, 2, 3, 0};
    if (!collectPrimvars(r, Counts{1, 4, 4}, M, &prim, error)) return false;
    out->push_back(std::move(prim));
    return true;
  };

  const std::string& n = r.name;
  if (n == "Sphere") return quadric(QuadricType::Sphere, 4);
  if (n == "Cylinder") return quadric(QuadricType::Cylinder, 4);
  if (n == "Cone") return quadric(QuadricType::Cone, 3);
  if (n == "Disk") return quadric(QuadricType::Disk, 3);
  if (n == "Paraboloid") return quadric(QuadricType::Paraboloid, 4);
  if (n == "Hyperboloid") return quadric(QuadricType::Hyperboloid, 7);
  if (n == "Torus") return quadric(QuadricType::Torus, 5);

  if (n == "Polygon") {
    prim.family = Family::Bilinear;
    if (!readP(r, M, 0, false, 0, &prim.P, error)) return false;
    size_t nv = prim.P.size();
    if (nv < 3) {
      *error = "Polygon needs at least 3 vertices, got " + std::to_string(nv);
      return false;
    }
    std::vector<uint32_t> idx(nv);
    for (size_t i = 0; i < nv; ++i) idx[i] = uint32_t(i);
    addConvexPolygon(idx, 0, &prim);
    prim.numFaces = uint32_t(prim.faces.size() / Primitive::kBilinearFaceWords);
    if (!collectPrimvars(r, Counts{1, nv, nv}, M, &prim, error)) return false;
    out->push_back(std::move(prim));
    return true;
  }

  if (n == "PointsPolygons") {
    if (r.args.size() < 2) {
      *error = "PointsPolygons expects nvertices and vertices arrays";
      return false;
    }
    std::vector<int> nverts = intArray(r.args[0]), verts = intArray(r.args[1]);
    size_t total = 0;
    int maxIndex = -1;
    for (int k : nverts) {
      if (k < 3) {
        *error = "PointsPolygons: a polygon needs at least 3 vertices, got " + std::to_string(k);
        return false;
      }
      total += size_t(k);
    }
    if (total != verts.size()) {
      *error = "PointsPolygons: nvertices sums to " + std::to_string(total) + " but " +
               std::to_string(verts.size()) + " vertex indices are given";
      return false;
    }
    for (int k : verts) {
      if (k < 0) {
        *error = "PointsPolygons: negative vertex index";
        return false;
      }
      maxIndex = std::max(maxIndex, k);
    }
    size_t numVerts = size_t(maxIndex + 1);
    prim.family = Family::Bilinear;
    if (!readP(r, M, numVerts, false, 0, &prim.P, error)) return false;
    size_t at = 0;
    std::vector<uint32_t> idx;
    for (size_t f = 0; f < nverts.size(); ++f) {
      idx.assign(verts.begin() + at, verts.begin() + at + nverts[f]);
      at += nverts[f];
      addConvexPolygon(idx, uint32_t(f), &prim);
    }
    prim.numFaces = uint32_t(prim.faces.size() / Primitive::kBilinearFaceWords);
    if (!collectPrimvars(r, Counts{nverts.size(), numVerts, numVerts}, M, &prim, error))
      return false;
    out->push_back(std::move(prim));
    return true;
  }

  if (n == "Patch") {
    const std::string* type = nullptr;
    for (const rib::Arg& a : r.args)
      if (a.kind == rib::Arg::Kind::String) type = &a.s;
    if (!type) {
      *error = "Patch expects a type (\"bilinear\" or \"bicubic\")";
      return false;
    }
    if (*type == "bilinear") {
      prim.family = Family::Bilinear;
      if (!readP(r, M, 4, true, 2, &prim.P, error)) return false;
      prim.faces = {0, 1, 2, 3, 0};
      if (!collectPrimvars(r, Counts{1, 4, 4}, M, &prim, error)) return false;
    } else if (*type == "bicubic") {
      prim.family = Family::Bicubic;
      if (!readP(r, M, 16, true, 4, &prim.P, error)) return false;
      prim.ubasis = item.attributes->ubasis;
      prim.vbasis = item.attributes->vbasis;
      for (uint32_t i = 0; i < 16; ++i) prim.faces.push_back(i);
      prim.faces.insert(prim.faces.end(), {0, 1, 2, 3, 0});
      if (!collectPrimvars(r, Counts{1, 4, 16}, M, &prim, error)) return false;
    } else {
      *error = "unknown patch type \"" + *type + "\"";
      return false;
    }
    out->push_back(std::move(prim));
    return true;
  }
  *error = r.name + " is not supported yet";
  return false;
}

}  // namespace tessera::geom
