// Geometric primitives on the host: what the split stage needs (a cheap evaluation of P in
// camera space for bounds and raster-size estimates) and what a dice kernel needs (the
// primitive record: family, parameters, control vertices, faces, primitive variables).
// Dicing itself (P, dPdu, dPdv, Ng, N, u, v, s, t, Cs, Os, primvars at every grid vertex)
// runs on the GPU in kernels/dice/<family>.comp; see DiceAbi.h for the record layout.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/state/GraphicsState.h"
#include "runtime/state/Matrix.h"

namespace tessera::geom {

using state::Matrix;
using state::Vec3;

// One dice kernel per family.
enum class Family : uint32_t { Quadric = 0, Bilinear = 1, Bicubic = 2 };
inline constexpr int kNumFamilies = 3;
const char* familyKernel(Family f);  // "dice/quadric.comp", ...

enum class QuadricType : uint32_t {
  Sphere = 0,
  Cylinder = 1,
  Cone = 2,
  Disk = 3,
  Paraboloid = 4,
  Hyperboloid = 5,
  Torus = 6
};

// How a primitive variable's values are spread over the surface.
enum class Interp : uint32_t { Constant = 0, Uniform = 1, Varying = 2, Vertex = 3 };

struct PrimVar {
  std::string name;
  rib::Declaration decl;
  Interp interp = Interp::Constant;
  int components = 1;                // floats per value (arrays: elements * per-element)
  std::vector<float> values;         // in camera space for points, vectors and normals
  std::vector<std::string> strings;  // string primvars (constant strings bind to shader params)
};

struct Primitive {
  Family family = Family::Quadric;
  QuadricType quadric = QuadricType::Sphere;
  std::array<float, 8> quadricParams{};  // the request's numbers (radius, zmin, zmax, thetamax..)
  Matrix objectToCamera;                 // quadrics are evaluated in object space
  // Bilinear / bicubic: control vertices in camera space, and faces. A bilinear face is the
  // vertex indices at (u,v) = (0,0), (1,0), (0,1), (1,1) plus its uniform index; a bicubic face
  // is 16 vertex indices (u fastest), 4 varying indices, and its uniform index.
  std::vector<Vec3> P;
  std::vector<uint32_t> faces;
  uint32_t numFaces = 1;
  std::array<float, 16> ubasis{}, vbasis{};  // bicubic
  std::vector<PrimVar> primvars;             // every primitive variable of the request
  bool hasN = false;                         // an "N" primvar replaces the geometric normal
  bool flipNormals = false;                  // orientation is right-handed (see GraphicsState)
  // Set by the frame loop: shading leaves Oi = Os = 1 everywhere (the split may then skip what
  // the front of a closed surface hides).
  bool opaque = false;
  std::shared_ptr<const state::Attributes> attributes;
  rib::SourceLoc loc;
  std::string requestName;

  static constexpr uint32_t kBilinearFaceWords = 5;
  static constexpr uint32_t kBicubicFaceWords = 21;
  uint32_t faceWords() const {
    return family == Family::Bicubic ? kBicubicFaceWords : kBilinearFaceWords;
  }
  const PrimVar* primvar(const std::string& name) const;
  // P at global parameters (u, v) in [0,1]^2 of a face, in camera space (for split decisions).
  Vec3 evalP(uint32_t face, double u, double v) const;
};

// Builds the primitives of one geometric request (PointsPolygons gives one primitive with
// many faces; a general convex polygon is split into quads and a triangle). Returns false
// with a message for malformed input (wrong counts, bad indices).
bool buildPrimitives(const state::GeometryItem& item, std::vector<Primitive>* out,
                     std::string* error);

// Object-space evaluation of a quadric: P, dP/du, dP/dv (for host tests and split).
void evalQuadric(QuadricType type, const std::array<float, 8>& params, double u, double v, Vec3* P,
                 Vec3* dPdu, Vec3* dPdv);

}  // namespace tessera::geom
