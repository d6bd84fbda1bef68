// The request stream: everything that enters Tessera (an ASCII, gzip or binary RIB file, or
// the RI C API) becomes a sequence of Requests delivered to a RequestHandler. The renderer's
// graphics state, the RIB writer and the ribtool verbs are all RequestHandlers.
//
// The positional argument kinds of every request are listed in tessera/rib/RequestTable.h;
// the reader is tessera/rib/Reader.h.
//
// API CONTRACT (docs/ARCHITECTURE.md): the runtime codes against this header; the owner of
// ribtools may extend it but must not change existing members.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::rib {

enum class ParamType { Float, Integer, String, Point, Vector, Normal, HPoint, Matrix, Color };
enum class StorageClass { Constant, Uniform, Varying, Vertex, FaceVarying };

// A parameter's declaration: "uniform float Kd", "varying color[2] Cs", "vertex point P".
struct Declaration {
  ParamType type = ParamType::Float;
  StorageClass storage = StorageClass::Uniform;
  int arraySize = 1;        // [n] in the declaration
  int colorComponents = 3;  // for Color
  bool inlineDeclared = false;
  // False for a parameter of a shader request (Surface, LightSource, ...) whose name was not
  // declared: RenderMan types it from the shader's own parameter list, so the reader keeps it
  // (numbers as Float, strings as String) and the renderer binds it by the shader's metadata.
  bool declared = true;
  // Floats per element: float 1, point/vector/normal/color 3 (color: colorComponents),
  // hpoint 4, matrix 16; integer/string 1.
  int componentsPerElement() const;
};

// A token-value pair of a parameter list, typed by its declaration (inline, Declare'd, or
// the RISpec's predefined ones: P, Pw, N, Cs, Os, s, t, st, fov, intensity, ...).
struct Param {
  std::string name;  // the bare name ("Kd"), without an inline declaration
  Declaration decl;
  std::vector<float> floats;         // Float, Point, Vector, Normal, HPoint, Matrix, Color
  std::vector<int> ints;             // Integer
  std::vector<std::string> strings;  // String
  size_t valueCount() const;         // number of scalar values given
};

using ParamList = std::vector<Param>;

// A positional argument of a request.
struct Arg {
  enum class Kind { Float, Int, String, FloatArray, IntArray, StringArray } kind = Kind::Float;
  float f = 0;
  int i = 0;
  std::string s;
  std::vector<float> fa;
  std::vector<int> ia;
  std::vector<std::string> sa;
};

struct SourceLoc {
  std::string file;  // "-" for stdin, "<api>" for the C API
  int line = 0;
};

struct Request {
  std::string name;       // "Sphere", "WorldBegin", ... exactly as in the RISpec binding
  std::vector<Arg> args;  // positional arguments, numbers widened as the request expects
  ParamList params;       // the parameter list, if the request takes one
  SourceLoc loc;

  // Helpers for consumers; throw std::out_of_range on a missing argument.
  float f(size_t i) const;
  int i(size_t i) const;
  const std::string& s(size_t i) const;
  const std::vector<float>& fa(size_t i) const;
  const std::vector<int>& ia(size_t i) const;
  const std::vector<std::string>& sa(size_t i) const;
  const Param* param(const std::string& name) const;
};

// Severity of a diagnostic produced while reading or interpreting requests.
enum class Severity { Info, Warning, Error, Severe };

struct Diagnostic {
  Severity severity;
  SourceLoc loc;
  std::string message;
};

class RequestHandler {
 public:
  virtual ~RequestHandler() = default;
  virtual void request(const Request& r) = 0;
  // "##" structure comments and RiArchiveRecord user records. type is "structure" for a
  // "##" line (text without the "##"), "comment" for RiArchiveRecord(RI_COMMENT) and
  // "verbatim" for RI_VERBATIM.
  virtual void archiveRecord(const std::string& type, const std::string& text, const SourceLoc&) {
    (void)type;
    (void)text;
  }

  // What the RI C API asks the handler that keeps a graphics state (the renderer's); a handler
  // that keeps none (a RIB writer) answers with these defaults.
  // RiTransformPoints: transforms n points (x y z each) in place from one coordinate system to
  // another ("object", "world", "camera", "shader", "screen", "NDC", "raster" or a
  // CoordinateSystem name), at the current state; false if a space is unknown.
  virtual bool transformPoints(const std::string& fromSpace, const std::string& toSpace, size_t n,
                               float* xyz) {
    (void)fromSpace;
    (void)toSpace;
    (void)n;
    (void)xyz;
    return false;
  }
  // RiProcedural with a user subdivide function: false when the object-space bound (xmin xmax
  // ymin ymax zmin zmax, current transform) lies entirely outside the view, so the procedural
  // is not expanded; else *detail = the bound's raster-space area (1e38 when not known).
  virtual bool proceduralDetail(const float bound[6], float* detail) {
    (void)bound;
    *detail = 1e38f;
    return true;
  }
};

}  // namespace tessera::rib
