// The RI C API: every ri.h call becomes a Request for the current context's handler (the
// renderer, or a RIB writer). Parameter-list sizes come from the declarations and the
// primitive's storage-class counts (tessera/rib/PrimVars.h).
#include "ri.h"

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "tessera/rib/Declarations.h"
#include "tessera/rib/PrimVars.h"
#include "tessera/rib/Reader.h"
#include "tessera/rib/RiApi.h"
#include "tessera/rib/Writer.h"

using namespace tessera::rib;

// ------------------------------------------------------------------- tokens and bases
#define TOKEN(var, text) RtToken var = const_cast<char*>(text)
TOKEN(RI_FRAMEBUFFER, "framebuffer");
TOKEN(RI_FILE, "file");
TOKEN(RI_RGB, "rgb");
TOKEN(RI_RGBA, "rgba");
TOKEN(RI_RGBZ, "rgbz");
TOKEN(RI_RGBAZ, "rgbaz");
TOKEN(RI_A, "a");
TOKEN(RI_Z, "z");
TOKEN(RI_AZ, "az");
TOKEN(RI_PERSPECTIVE, "perspective");
TOKEN(RI_ORTHOGRAPHIC, "orthographic");
TOKEN(RI_HIDDEN, "hidden");
TOKEN(RI_PAINT, "paint");
TOKEN(RI_CONSTANT, "constant");
TOKEN(RI_SMOOTH, "smooth");
TOKEN(RI_FLATNESS, "flatness");
TOKEN(RI_FOV, "fov");
TOKEN(RI_AMBIENTLIGHT, "ambientlight");
TOKEN(RI_POINTLIGHT, "pointlight");
TOKEN(RI_DISTANTLIGHT, "distantlight");
TOKEN(RI_SPOTLIGHT, "spotlight");
TOKEN(RI_INTENSITY, "intensity");
TOKEN(RI_LIGHTCOLOR, "lightcolor");
TOKEN(RI_FROM, "from");
TOKEN(RI_TO, "to");
TOKEN(RI_CONEANGLE, "coneangle");
TOKEN(RI_CONEDELTAANGLE, "conedeltaangle");
TOKEN(RI_BEAMDISTRIBUTION, "beamdistribution");
TOKEN(RI_MATTE, "matte");
TOKEN(RI_METAL, "metal");
TOKEN(RI_SHINYMETAL, "shinymetal");
TOKEN(RI_PLASTIC, "plastic");
TOKEN(RI_PAINTEDPLASTIC, "paintedplastic");
TOKEN(RI_KA, "Ka");
TOKEN(RI_KD, "Kd");
TOKEN(RI_KS, "Ks");
TOKEN(RI_ROUGHNESS, "roughness");
TOKEN(RI_KR, "Kr");
TOKEN(RI_TEXTURENAME, "texturename");
TOKEN(RI_SPECULARCOLOR, "specularcolor");
TOKEN(RI_DEPTHCUE, "depthcue");
TOKEN(RI_FOG, "fog");
TOKEN(RI_BUMPY, "bumpy");
TOKEN(RI_MINDISTANCE, "mindistance");
TOKEN(RI_MAXDISTANCE, "maxdistance");
TOKEN(RI_BACKGROUND, "background");
TOKEN(RI_DISTANCE, "distance");
TOKEN(RI_AMPLITUDE, "amplitude");
TOKEN(RI_RASTER, "raster");
TOKEN(RI_SCREEN, "screen");
TOKEN(RI_CAMERA, "camera");
TOKEN(RI_WORLD, "world");
TOKEN(RI_OBJECT, "object");
TOKEN(RI_NDC, "NDC");
TOKEN(RI_INSIDE, "inside");
TOKEN(RI_OUTSIDE, "outside");
TOKEN(RI_LH, "lh");
TOKEN(RI_RH, "rh");
TOKEN(RI_P, "P");
TOKEN(RI_PZ, "Pz");
TOKEN(RI_PW, "Pw");
TOKEN(RI_N, "N");
TOKEN(RI_NP, "Np");
TOKEN(RI_CS, "Cs");
TOKEN(RI_OS, "Os");
TOKEN(RI_S, "s");
TOKEN(RI_T, "t");
TOKEN(RI_ST, "st");
TOKEN(RI_BILINEAR, "bilinear");
TOKEN(RI_BICUBIC, "bicubic");
TOKEN(RI_LINEAR, "linear");
TOKEN(RI_CUBIC, "cubic");
TOKEN(RI_PRIMITIVE, "primitive");
TOKEN(RI_INTERSECTION, "intersection");
TOKEN(RI_UNION, "union");
TOKEN(RI_DIFFERENCE, "difference");
TOKEN(RI_PERIODIC, "periodic");
TOKEN(RI_NONPERIODIC, "nonperiodic");
TOKEN(RI_CLAMP, "clamp");
TOKEN(RI_BLACK, "black");
TOKEN(RI_IGNORE, "ignore");
TOKEN(RI_PRINT, "print");
TOKEN(RI_ABORT, "abort");
TOKEN(RI_HANDLER, "handler");
TOKEN(RI_COMMENT, "comment");
TOKEN(RI_STRUCTURE, "structure");
TOKEN(RI_VERBATIM, "verbatim");
TOKEN(RI_IDENTIFIER, "identifier");
TOKEN(RI_NAME, "name");
TOKEN(RI_SHADINGGROUP, "shadinggroup");
TOKEN(RI_WIDTH, "width");
TOKEN(RI_CONSTANTWIDTH, "constantwidth");

RtBasis RiBezierBasis = {{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0}};
RtBasis RiBSplineBasis = {{-1.0f / 6, 0.5f, -0.5f, 1.0f / 6},
                          {0.5f, -1, 0.5f, 0},
                          {-0.5f, 0, 0.5f, 0},
                          {1.0f / 6, 2.0f / 3, 1.0f / 6, 0}};
RtBasis RiCatmullRomBasis = {
    {-0.5f, 1.5f, -1.5f, 0.5f}, {1, -2.5f, 2, -0.5f}, {-0.5f, 0, 0.5f, 0}, {0, 1, 0, 0}};
RtBasis RiHermiteBasis = {{2, 1, -2, 1}, {-3, -2, 3, -1}, {0, 1, 0, 0}, {1, 0, 0, 0}};
RtBasis RiPowerBasis = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

RtInt RiLastError = RIE_NOERROR;

// ------------------------------------------------------------------- filters, handlers

RtFloat RiBoxFilter(RtFloat, RtFloat, RtFloat, RtFloat) {
  return 1.0f;
}

RtFloat RiTriangleFilter(RtFloat x, RtFloat y, RtFloat xwidth, RtFloat ywidth) {
  const float hx = xwidth * 0.5f, hy = ywidth * 0.5f, ax = std::fabs(x), ay = std::fabs(y);
  if (ax > hx || ay > hy) return 0;
  return ((hx - ax) / hx) * ((hy - ay) / hy);
}

RtFloat RiGaussianFilter(RtFloat x, RtFloat y, RtFloat xwidth, RtFloat ywidth) {
  x *= 2.0f / xwidth;
  y *= 2.0f / ywidth;
  return std::exp(-2.0f * (x * x + y * y));
}

RtFloat RiCatmullRomFilter(RtFloat x, RtFloat y, RtFloat, RtFloat) {
  const float r2 = x * x + y * y, r = std::sqrt(r2);
  if (r >= 2) return 0;
  if (r < 1) return 3 * r * r2 - 5 * r2 + 2;
  return -r * r2 + 5 * r2 - 8 * r + 4;
}

RtFloat RiSincFilter(RtFloat x, RtFloat y, RtFloat, RtFloat) {
  auto sinc = [](float v) {
    if (v == 0) return 1.0f;
    v *= std::numbers::pi_v<float>;
    return std::sin(v) / v;
  };
  return sinc(x) * sinc(y);
}

RtVoid RiErrorIgnore(RtInt, RtInt, char*) {}
RtVoid RiErrorPrint(RtInt code, RtInt severity, char* msg) {
  static const char* kSev[] = {"info", "warning", "error", "severe error"};
  std::fprintf(stderr, "<api>: %s: %s (RI error %d)\n", kSev[severity & 3], msg ? msg : "",
               int(code));
}
RtVoid RiErrorAbort(RtInt code, RtInt severity, char* msg) {
  RiErrorPrint(code, severity, msg);
  if (severity >= RIE_ERROR) std::exit(1);
}

// The built-in procedurals are recognised by address (RiProcedural turns them into
// Procedural requests); called directly (e.g. from another procedural's Subdivide) they emit a
// Procedural request with an unbounded bound, which the renderer expands at once.
namespace {
void emitBuiltinProcedural(const char* kind, RtPointer data);
}
RtVoid RiProcDelayedReadArchive(RtPointer data, RtFloat) {
  emitBuiltinProcedural("DelayedReadArchive", data);
}
RtVoid RiProcRunProgram(RtPointer data, RtFloat) {
  emitBuiltinProcedural("RunProgram", data);
}
RtVoid RiProcDynamicLoad(RtPointer data, RtFloat) {
  emitBuiltinProcedural("DynamicLoad", data);
}
// RiProcFree frees what the caller allocated for the built-in procedurals: PRMan's convention
// is one malloc'ed array of string pointers (the strings themselves belong to the caller).
RtVoid RiProcFree(RtPointer data) {
  std::free(data);
}

// ------------------------------------------------------------------- contexts

namespace {

struct Context {
  std::unique_ptr<Writer> writer;
  std::unique_ptr<RequestHandler> owned;
  RequestHandler* out = nullptr;
  bool writesRib = false;
  DeclarationTable decls;
  RiErrorSink errorSink;  // a ScopedRiContext's, instead of the RiErrorHandler
  std::vector<std::pair<int, int>> steps{{3, 3}};
  int nextLight = 1, nextObject = 1, seq = 0;
};

Context* gCurrent = nullptr;
RequestHandler* gRenderHandler = nullptr;
RenderHandlerFactory gFactory;
RtErrorHandler gErrorHandler = RiErrorPrint;
WriterOptions gNextWriter;  // set by RiOption("rib", ...) outside a context
bool gForceGzip = false;
std::set<std::string> gInterned;
DeclarationTable gPreDecls;  // RiDeclare before RiBegin: copied into new contexts

void riError(RtInt code, RtInt severity, const std::string& msg) {
  RiLastError = code;
  if (gCurrent && gCurrent->errorSink) {
    gCurrent->errorSink(code, severity, msg);
    return;
  }
  std::string m = msg;
  gErrorHandler(code, severity, m.data());
}

Context* ctx(const char* call) {
  if (!gCurrent) riError(RIE_NOTSTARTED, RIE_ERROR, std::string(call) + " before RiBegin");
  return gCurrent;
}

struct Req {
  Request r;
  explicit Req(const char* name) { r.name = name; }
  Req& f(float v) {
    Arg a;
    a.kind = Arg::Kind::Float;
    a.f = v;
    r.args.push_back(std::move(a));
    return *this;
  }
  Req& i(int v) {
    Arg a;
    a.kind = Arg::Kind::Int;
    a.i = v;
    r.args.push_back(std::move(a));
    return *this;
  }
  Req& s(const char* v) {
    Arg a;
    a.kind = Arg::Kind::String;
    a.s = v ? v : "";
    r.args.push_back(std::move(a));
    return *this;
  }
  Req& fa(const float* v, size_t n) {
    Arg a;
    a.kind = Arg::Kind::FloatArray;
    if (v) a.fa.assign(v, v + n);
    r.args.push_back(std::move(a));
    return *this;
  }
  Req& ia(const int* v, size_t n) {
    Arg a;
    a.kind = Arg::Kind::IntArray;
    if (v) a.ia.assign(v, v + n);
    r.args.push_back(std::move(a));
    return *this;
  }
  Req& sa(char* const* v, size_t n) {
    Arg a;
    a.kind = Arg::Kind::StringArray;
    for (size_t k = 0; v && k < n; ++k) a.sa.push_back(v[k] ? v[k] : "");
    r.args.push_back(std::move(a));
    return *this;
  }
};

void emit(Request& r) {
  Context* c = ctx(r.name.c_str());
  if (!c) return;
  r.loc = SourceLoc{"<api>", ++c->seq};
  const std::string& n = r.name;
  if (n == "AttributeBegin" || n == "WorldBegin" || n == "FrameBegin" || n == "SolidBegin" ||
      n == "ObjectBegin")
    c->steps.push_back(c->steps.back());
  else if ((n == "AttributeEnd" || n == "WorldEnd" || n == "FrameEnd" || n == "SolidEnd" ||
            n == "ObjectEnd") &&
           c->steps.size() > 1)
    c->steps.pop_back();
  else if (n == "Basis")
    c->steps.back() = {r.args[1].i, r.args[3].i};
  c->out->request(r);
}

// Builds the parameter list: sizes from the declaration and the primitive's counts (all 1
// for a non-primitive request).
void addParams(Request& r, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Context* c = gCurrent;
  if (!c) return;
  PrimitiveCounts counts;
  std::string err;
  bool prim = false;
  if (r.name == "Polygon" || r.name == "Points") {
    // The vertex count is the positional nverts/npoints the caller stashed in args.
    prim = true;
    size_t nv = size_t(std::max(0, r.args.back().i));
    counts.varying = counts.vertex = counts.faceVarying = nv;
  } else {
    prim = primitiveCounts(r, &counts, &err, c->steps.back().first, c->steps.back().second);
    if (!prim && !err.empty()) {
      riError(RIE_CONSISTENCY, RIE_ERROR, r.name + ": " + err);
      return;
    }
  }
  if (!prim) counts.varying = counts.vertex = counts.faceVarying = 1;
  for (RtInt k = 0; k < n; ++k) {
    if (!tokens || !tokens[k]) break;
    Param p;
    if (!c->decls.resolve(tokens[k], &p.name, &p.decl, &err)) {
      riError(RIE_BADTOKEN, RIE_ERROR, r.name + ": " + err);
      continue;
    }
    if (!parms || !parms[k]) {
      riError(RIE_MISSINGDATA, RIE_ERROR, r.name + ": no value for \"" + p.name + "\"");
      continue;
    }
    const size_t cnt = counts.of(p.decl.storage) * size_t(p.decl.arraySize) *
                       size_t(p.decl.componentsPerElement());
    switch (p.decl.type) {
      case ParamType::String: {
        char** v = static_cast<char**>(parms[k]);
        for (size_t j = 0; j < cnt; ++j) p.strings.push_back(v[j] ? v[j] : "");
        break;
      }
      case ParamType::Integer: {
        const RtInt* v = static_cast<const RtInt*>(parms[k]);
        p.ints.assign(v, v + cnt);
        break;
      }
      default: {
        const RtFloat* v = static_cast<const RtFloat*>(parms[k]);
        p.floats.assign(v, v + cnt);
      }
    }
    r.params.push_back(std::move(p));
  }
}

struct VarArgs {
  std::vector<RtToken> tokens;
  std::vector<RtPointer> values;
  RtInt n() const { return RtInt(tokens.size()); }
  RtToken* t() { return tokens.data(); }
  RtPointer* v() { return values.data(); }
};
void collect(va_list ap, VarArgs& out) {
  for (;;) {
    RtToken t = va_arg(ap, RtToken);
    if (!t) break;
    out.tokens.push_back(t);
    out.values.push_back(va_arg(ap, RtPointer));
  }
}
#define VARARGS(last)   \
  VarArgs va;           \
  {                     \
    va_list ap;         \
    va_start(ap, last); \
    collect(ap, va);    \
    va_end(ap);         \
  }

void simple(const char* name) {
  Req q(name);
  emit(q.r);
}

void withParams(Req& q, RtInt n, RtToken tokens[], RtPointer parms[]) {
  if (!ctx(q.r.name.c_str())) return;
  addParams(q.r, n, tokens, parms);
  emit(q.r);
}

const char* filterName(RtFilterFunc f) {
  if (f == RiBoxFilter) return "box";
  if (f == RiTriangleFilter) return "triangle";
  if (f == RiCatmullRomFilter) return "catmull-rom";
  if (f == RiGaussianFilter) return "gaussian";
  if (f == RiSincFilter) return "sinc";
  return nullptr;
}

const char* filterOrBox(RtFilterFunc f, const char* call) {
  const char* n = filterName(f);
  if (!n) {
    riError(RIE_INCAPABLE, RIE_WARNING,
            std::string(call) + ": a user filter function cannot be passed on; using box");
    n = "box";
  }
  return n;
}

}  // namespace

namespace tessera::rib {
void setRenderHandler(RequestHandler* handler) {
  gRenderHandler = handler;
}
void setRenderHandlerFactory(RenderHandlerFactory f) {
  gFactory = std::move(f);
}

ScopedRiContext::ScopedRiContext(RequestHandler& handler, const DeclarationTable* decls,
                                 RiErrorSink onError)
    : previous_(gCurrent) {
  auto* c = new Context;
  c->decls = decls ? *decls : gPreDecls;
  c->out = &handler;
  c->errorSink = std::move(onError);
  context_ = c;
  gCurrent = c;
}

ScopedRiContext::~ScopedRiContext() {
  delete static_cast<Context*>(context_);
  gCurrent = static_cast<Context*>(previous_);
}
}  // namespace tessera::rib

// ------------------------------------------------------------------- the API

RtToken RiDeclare(char* name, char* declaration) {
  if (!name) return nullptr;
  std::string err;
  auto d = parseDeclaration(declaration ? declaration : "", false, nullptr, &err,
                            gCurrent ? gCurrent->decls.colorComponents() : 3);
  if (!d) {
    riError(RIE_SYNTAX, RIE_ERROR, std::string("RiDeclare \"") + name + "\": " + err);
    return nullptr;
  }
  const std::string& tok = *gInterned.insert(name).first;
  if (!gCurrent) gPreDecls.declare(name, *d);
  if (gCurrent) {
    gCurrent->decls.declare(name, *d);
    Req q("Declare");
    q.s(name).s(declaration);
    emit(q.r);
  }
  return const_cast<char*>(tok.c_str());
}

RtVoid RiBegin(RtToken name) {
  auto c = std::make_unique<Context>();
  c->decls = gPreDecls;
  if (name && *name) {
    WriterOptions o = writerOptionsForPath(name, gNextWriter);
    if (gForceGzip) o.gzip = true;
    c->writer = std::make_unique<Writer>(name, o);
    if (!c->writer->ok()) {
      riError(RIE_NOFILE, RIE_SEVERE,
              "RiBegin: cannot write " + std::string(name) + ": " + c->writer->error());
      return;
    }
    c->out = c->writer.get();
    c->writesRib = true;
  } else if (gFactory) {
    c->owned = gFactory();
    c->out = c->owned.get();
  } else if (gRenderHandler) {
    c->out = gRenderHandler;
  } else {
    c->writer = std::make_unique<Writer>("-", gNextWriter);
    c->out = c->writer.get();
    c->writesRib = true;
  }
  gCurrent = c.release();
}

RtVoid RiEnd(void) {
  Context* c = ctx("RiEnd");
  if (!c) return;
  if (c->writer && !c->writer->close())
    riError(RIE_SYSTEM, RIE_ERROR, "RiEnd: writing RIB: " + c->writer->error());
  delete c;
  gCurrent = nullptr;
}

RtContextHandle RiGetContext(void) {
  return gCurrent;
}
RtVoid RiContext(RtContextHandle handle) {
  gCurrent = static_cast<Context*>(handle);
}

RtVoid RiFrameBegin(RtInt frame) {
  Req q("FrameBegin");
  q.i(frame);
  emit(q.r);
}
RtVoid RiFrameEnd(void) {
  simple("FrameEnd");
}
RtVoid RiWorldBegin(void) {
  simple("WorldBegin");
}
RtVoid RiWorldEnd(void) {
  simple("WorldEnd");
}

RtVoid RiFormat(RtInt xres, RtInt yres, RtFloat aspect) {
  Req q("Format");
  q.i(xres).i(yres).f(aspect);
  emit(q.r);
}
RtVoid RiFrameAspectRatio(RtFloat aspect) {
  Req q("FrameAspectRatio");
  q.f(aspect);
  emit(q.r);
}
RtVoid RiScreenWindow(RtFloat l, RtFloat r, RtFloat b, RtFloat t) {
  Req q("ScreenWindow");
  q.f(l).f(r).f(b).f(t);
  emit(q.r);
}
RtVoid RiCropWindow(RtFloat a, RtFloat b, RtFloat c, RtFloat d) {
  Req q("CropWindow");
  q.f(a).f(b).f(c).f(d);
  emit(q.r);
}
RtVoid RiProjection(RtToken name, ...) {
  VARARGS(name);
  RiProjectionV(name, va.n(), va.t(), va.v());
}
RtVoid RiProjectionV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Projection");
  q.s(name);
  withParams(q, n, tokens, parms);
}
RtVoid RiClipping(RtFloat hither, RtFloat yon) {
  Req q("Clipping");
  q.f(hither).f(yon);
  emit(q.r);
}
RtVoid RiClippingPlane(RtFloat x, RtFloat y, RtFloat z, RtFloat nx, RtFloat ny, RtFloat nz) {
  Req q("ClippingPlane");
  q.f(x).f(y).f(z).f(nx).f(ny).f(nz);
  emit(q.r);
}
RtVoid RiDepthOfField(RtFloat fstop, RtFloat focallength, RtFloat focaldistance) {
  Req q("DepthOfField");
  if (fstop < float(RI_INFINITY)) q.f(fstop).f(focallength).f(focaldistance);
  emit(q.r);
}
RtVoid RiShutter(RtFloat a, RtFloat b) {
  Req q("Shutter");
  q.f(a).f(b);
  emit(q.r);
}
RtVoid RiPixelVariance(RtFloat v) {
  Req q("PixelVariance");
  q.f(v);
  emit(q.r);
}
RtVoid RiPixelSamples(RtFloat x, RtFloat y) {
  Req q("PixelSamples");
  q.f(x).f(y);
  emit(q.r);
}
RtVoid RiPixelFilter(RtFilterFunc f, RtFloat xw, RtFloat yw) {
  Req q("PixelFilter");
  q.s(filterOrBox(f, "RiPixelFilter")).f(xw).f(yw);
  emit(q.r);
}
RtVoid RiExposure(RtFloat gain, RtFloat gamma) {
  Req q("Exposure");
  q.f(gain).f(gamma);
  emit(q.r);
}
RtVoid RiImager(RtToken name, ...) {
  VARARGS(name);
  RiImagerV(name, va.n(), va.t(), va.v());
}
RtVoid RiImagerV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Imager");
  q.s(name);
  withParams(q, n, tokens, parms);
}
RtVoid RiQuantize(RtToken type, RtInt one, RtInt min, RtInt max, RtFloat ampl) {
  Req q("Quantize");
  q.s(type).i(one).i(min).i(max).f(ampl);
  emit(q.r);
}
RtVoid RiDisplay(char* name, RtToken type, RtToken mode, ...) {
  VARARGS(mode);
  RiDisplayV(name, type, mode, va.n(), va.t(), va.v());
}
RtVoid RiDisplayV(char* name, RtToken type, RtToken mode, RtInt n, RtToken tokens[],
                  RtPointer parms[]) {
  Req q("Display");
  q.s(name).s(type).s(mode);
  withParams(q, n, tokens, parms);
}
RtVoid RiHider(RtToken type, ...) {
  VARARGS(type);
  RiHiderV(type, va.n(), va.t(), va.v());
}
RtVoid RiHiderV(RtToken type, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Hider");
  q.s(type);
  withParams(q, n, tokens, parms);
}
RtVoid RiColorSamples(RtInt n, RtFloat nRGB[], RtFloat RGBn[]) {
  Context* c = ctx("RiColorSamples");
  if (!c || n < 1) return;
  Req q("ColorSamples");
  q.fa(nRGB, size_t(3 * n)).fa(RGBn, size_t(3 * n));
  c->decls.setColorComponents(n);
  emit(q.r);
}
RtVoid RiRelativeDetail(RtFloat v) {
  Req q("RelativeDetail");
  q.f(v);
  emit(q.r);
}
RtVoid RiOption(RtToken name, ...) {
  VARARGS(name);
  RiOptionV(name, va.n(), va.t(), va.v());
}
RtVoid RiOptionV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  if (name && std::strcmp(name, "rib") == 0) {
    // RIB output settings, given before RiBegin: "format" "ascii"|"binary",
    // "compression" "none"|"gzip".
    for (RtInt k = 0; k < n; ++k) {
      if (!tokens[k] || !parms[k]) continue;
      const char* v = static_cast<char**>(parms[k])[0];
      if (!v) continue;
      if (std::strcmp(tokens[k], "format") == 0 || std::strstr(tokens[k], " format"))
        gNextWriter.encoding = std::strcmp(v, "binary") == 0 ? Encoding::Binary : Encoding::Ascii;
      else if (std::strcmp(tokens[k], "compression") == 0 || std::strstr(tokens[k], " compression"))
        gForceGzip = std::strcmp(v, "gzip") == 0;
    }
    if (!gCurrent) return;
  }
  if (!gCurrent) {
    riError(RIE_NOTSTARTED, RIE_ERROR, "RiOption before RiBegin");
    return;
  }
  Req q("Option");
  q.s(name);
  if (name && std::strcmp(name, "rib") == 0) {
    // Declared on the fly so the request can be written and read back.
    gCurrent->decls.declare("format", *parseDeclaration("string", false, nullptr, nullptr));
    gCurrent->decls.declare("compression", *parseDeclaration("string", false, nullptr, nullptr));
  }
  withParams(q, n, tokens, parms);
}

RtVoid RiAttributeBegin(void) {
  simple("AttributeBegin");
}
RtVoid RiAttributeEnd(void) {
  simple("AttributeEnd");
}
RtVoid RiColor(RtColor color) {
  Context* c = ctx("RiColor");
  if (!c) return;
  Req q("Color");
  q.fa(color, size_t(c->decls.colorComponents()));
  emit(q.r);
}
RtVoid RiOpacity(RtColor color) {
  Context* c = ctx("RiOpacity");
  if (!c) return;
  Req q("Opacity");
  q.fa(color, size_t(c->decls.colorComponents()));
  emit(q.r);
}
RtVoid RiTextureCoordinates(RtFloat s1, RtFloat t1, RtFloat s2, RtFloat t2, RtFloat s3, RtFloat t3,
                            RtFloat s4, RtFloat t4) {
  Req q("TextureCoordinates");
  q.f(s1).f(t1).f(s2).f(t2).f(s3).f(t3).f(s4).f(t4);
  emit(q.r);
}
RtLightHandle RiLightSource(RtToken name, ...) {
  VARARGS(name);
  return RiLightSourceV(name, va.n(), va.t(), va.v());
}
static RtLightHandle light(const char* req, RtToken name, RtInt n, RtToken tokens[],
                           RtPointer parms[]) {
  Context* c = ctx(req);
  if (!c) return nullptr;
  const int seq = c->nextLight++;
  Req q(req);
  q.s(name).i(seq);
  withParams(q, n, tokens, parms);
  return reinterpret_cast<RtLightHandle>(intptr_t(seq));
}
RtLightHandle RiLightSourceV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  return light("LightSource", name, n, tokens, parms);
}
RtLightHandle RiAreaLightSource(RtToken name, ...) {
  VARARGS(name);
  return RiAreaLightSourceV(name, va.n(), va.t(), va.v());
}
RtLightHandle RiAreaLightSourceV(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) {
  return light("AreaLightSource", name, n, tokens, parms);
}
RtVoid RiIlluminate(RtLightHandle l, RtBoolean onoff) {
  Req q("Illuminate");
  q.i(int(reinterpret_cast<intptr_t>(l))).i(onoff ? 1 : 0);
  emit(q.r);
}

#define SHADER_CALL(Fn, ReqName)                                             \
  RtVoid Fn(RtToken name, ...) {                                             \
    VARARGS(name);                                                           \
    Fn##V(name, va.n(), va.t(), va.v());                                     \
  }                                                                          \
  RtVoid Fn##V(RtToken name, RtInt n, RtToken tokens[], RtPointer parms[]) { \
    Req q(ReqName);                                                          \
    q.s(name);                                                               \
    withParams(q, n, tokens, parms);                                         \
  }
SHADER_CALL(RiSurface, "Surface")
SHADER_CALL(RiAtmosphere, "Atmosphere")
SHADER_CALL(RiInterior, "Interior")
SHADER_CALL(RiExterior, "Exterior")
SHADER_CALL(RiDeformation, "Deformation")
SHADER_CALL(RiDisplacement, "Displacement")
SHADER_CALL(RiAttribute, "Attribute")
SHADER_CALL(RiGeometry, "Geometry")
SHADER_CALL(RiPatch, "Patch")

RtVoid RiShadingRate(RtFloat size) {
  Req q("ShadingRate");
  q.f(size);
  emit(q.r);
}
RtVoid RiShadingInterpolation(RtToken type) {
  Req q("ShadingInterpolation");
  q.s(type);
  emit(q.r);
}
RtVoid RiMatte(RtBoolean onoff) {
  Req q("Matte");
  q.i(onoff ? 1 : 0);
  emit(q.r);
}
RtVoid RiBound(RtBound b) {
  Req q("Bound");
  q.fa(b, 6);
  emit(q.r);
}
RtVoid RiDetail(RtBound b) {
  Req q("Detail");
  q.fa(b, 6);
  emit(q.r);
}
RtVoid RiDetailRange(RtFloat a, RtFloat b, RtFloat c, RtFloat d) {
  Req q("DetailRange");
  q.f(a).f(b).f(c).f(d);
  emit(q.r);
}
RtVoid RiGeometricApproximation(RtToken type, RtFloat value) {
  Req q("GeometricApproximation");
  q.s(type).f(value);
  emit(q.r);
}
RtVoid RiOrientation(RtToken o) {
  Req q("Orientation");
  q.s(o);
  emit(q.r);
}
RtVoid RiReverseOrientation(void) {
  simple("ReverseOrientation");
}
RtVoid RiSides(RtInt sides) {
  Req q("Sides");
  q.i(sides);
  emit(q.r);
}

RtVoid RiIdentity(void) {
  simple("Identity");
}
RtVoid RiTransform(RtMatrix m) {
  Req q("Transform");
  q.fa(&m[0][0], 16);
  emit(q.r);
}
RtVoid RiConcatTransform(RtMatrix m) {
  Req q("ConcatTransform");
  q.fa(&m[0][0], 16);
  emit(q.r);
}
RtVoid RiPerspective(RtFloat fov) {
  Req q("Perspective");
  q.f(fov);
  emit(q.r);
}
RtVoid RiTranslate(RtFloat x, RtFloat y, RtFloat z) {
  Req q("Translate");
  q.f(x).f(y).f(z);
  emit(q.r);
}
RtVoid RiRotate(RtFloat a, RtFloat x, RtFloat y, RtFloat z) {
  Req q("Rotate");
  q.f(a).f(x).f(y).f(z);
  emit(q.r);
}
RtVoid RiScale(RtFloat x, RtFloat y, RtFloat z) {
  Req q("Scale");
  q.f(x).f(y).f(z);
  emit(q.r);
}
RtVoid RiSkew(RtFloat a, RtFloat x1, RtFloat y1, RtFloat z1, RtFloat x2, RtFloat y2, RtFloat z2) {
  Req q("Skew");
  q.f(a).f(x1).f(y1).f(z1).f(x2).f(y2).f(z2);
  emit(q.r);
}
RtVoid RiCoordinateSystem(RtToken space) {
  Req q("CoordinateSystem");
  q.s(space);
  emit(q.r);
}
RtVoid RiCoordSysTransform(RtToken space) {
  Req q("CoordSysTransform");
  q.s(space);
  emit(q.r);
}
RtPoint* RiTransformPoints(RtToken fromspace, RtToken tospace, RtInt n, RtPoint points[]) {
  Context* c = ctx("RiTransformPoints");
  if (!c || !fromspace || !tospace || n < 0 || (n > 0 && !points)) return nullptr;
  // The transformations live in the graphics state the context feeds (a renderer's); a RIB
  // writer keeps none.
  if (c->writesRib) {
    riError(
        RIE_INCAPABLE, RIE_WARNING,
        "RiTransformPoints: coordinate systems are known only when rendering (RiBegin(RI_NULL))");
    return nullptr;
  }
  if (!c->out->transformPoints(fromspace, tospace, size_t(n), n > 0 ? &points[0][0] : nullptr))
    return nullptr;  // RISpec: NULL when a space is unknown (or the transform is singular)
  return points;
}
RtVoid RiTransformBegin(void) {
  simple("TransformBegin");
}
RtVoid RiTransformEnd(void) {
  simple("TransformEnd");
}

RtVoid RiPolygon(RtInt nverts, ...) {
  VARARGS(nverts);
  RiPolygonV(nverts, va.n(), va.t(), va.v());
}
RtVoid RiPolygonV(RtInt nverts, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Polygon");
  q.i(nverts);  // removed after the parameter list is sized
  if (!ctx("RiPolygon")) return;
  addParams(q.r, n, tokens, parms);
  q.r.args.clear();
  emit(q.r);
}
RtVoid RiGeneralPolygon(RtInt nloops, RtInt nverts[], ...) {
  VARARGS(nverts);
  RiGeneralPolygonV(nloops, nverts, va.n(), va.t(), va.v());
}
RtVoid RiGeneralPolygonV(RtInt nloops, RtInt nverts[], RtInt n, RtToken tokens[],
                         RtPointer parms[]) {
  Req q("GeneralPolygon");
  q.ia(nverts, size_t(nloops));
  withParams(q, n, tokens, parms);
}
static size_t sum(const RtInt* v, RtInt n) {
  size_t s = 0;
  for (RtInt k = 0; v && k < n; ++k) s += size_t(std::max(0, v[k]));
  return s;
}
RtVoid RiPointsPolygons(RtInt npolys, RtInt nverts[], RtInt verts[], ...) {
  VARARGS(verts);
  RiPointsPolygonsV(npolys, nverts, verts, va.n(), va.t(), va.v());
}
RtVoid RiPointsPolygonsV(RtInt npolys, RtInt nverts[], RtInt verts[], RtInt n, RtToken tokens[],
                         RtPointer parms[]) {
  Req q("PointsPolygons");
  q.ia(nverts, size_t(npolys)).ia(verts, sum(nverts, npolys));
  withParams(q, n, tokens, parms);
}
RtVoid RiPointsGeneralPolygons(RtInt npolys, RtInt nloops[], RtInt nverts[], RtInt verts[], ...) {
  VARARGS(verts);
  RiPointsGeneralPolygonsV(npolys, nloops, nverts, verts, va.n(), va.t(), va.v());
}
RtVoid RiPointsGeneralPolygonsV(RtInt npolys, RtInt nloops[], RtInt nverts[], RtInt verts[],
                                RtInt n, RtToken tokens[], RtPointer parms[]) {
  const size_t loops = sum(nloops, npolys);
  Req q("PointsGeneralPolygons");
  q.ia(nloops, size_t(npolys)).ia(nverts, loops).ia(verts, sum(nverts, RtInt(loops)));
  withParams(q, n, tokens, parms);
}
static void basisArg(Req& q, RtBasis b) {
  if (b == RiBezierBasis)
    q.s("bezier");
  else if (b == RiBSplineBasis)
    q.s("b-spline");
  else if (b == RiCatmullRomBasis)
    q.s("catmull-rom");
  else if (b == RiHermiteBasis)
    q.s("hermite");
  else if (b == RiPowerBasis)
    q.s("power");
  else
    q.fa(&b[0][0], 16);
}
RtVoid RiBasis(RtBasis ubasis, RtInt ustep, RtBasis vbasis, RtInt vstep) {
  Req q("Basis");
  basisArg(q, ubasis);
  q.i(ustep);
  basisArg(q, vbasis);
  q.i(vstep);
  emit(q.r);
}
RtVoid RiPatchMesh(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, ...) {
  VARARGS(vwrap);
  RiPatchMeshV(type, nu, uwrap, nv, vwrap, va.n(), va.t(), va.v());
}
RtVoid RiPatchMeshV(RtToken type, RtInt nu, RtToken uwrap, RtInt nv, RtToken vwrap, RtInt n,
                    RtToken tokens[], RtPointer parms[]) {
  Req q("PatchMesh");
  q.s(type).i(nu).s(uwrap).i(nv).s(vwrap);
  withParams(q, n, tokens, parms);
}
RtVoid RiNuPatch(RtInt nu, RtInt uorder, RtFloat uknot[], RtFloat umin, RtFloat umax, RtInt nv,
                 RtInt vorder, RtFloat vknot[], RtFloat vmin, RtFloat vmax, ...) {
  VARARGS(vmax);
  RiNuPatchV(nu, uorder, uknot, umin, umax, nv, vorder, vknot, vmin, vmax, va.n(), va.t(), va.v());
}
RtVoid RiNuPatchV(RtInt nu, RtInt uorder, RtFloat uknot[], RtFloat umin, RtFloat umax, RtInt nv,
                  RtInt vorder, RtFloat vknot[], RtFloat vmin, RtFloat vmax, RtInt n,
                  RtToken tokens[], RtPointer parms[]) {
  Req q("NuPatch");
  q.i(nu).i(uorder).fa(uknot, size_t(std::max(0, nu + uorder))).f(umin).f(umax);
  q.i(nv).i(vorder).fa(vknot, size_t(std::max(0, nv + vorder))).f(vmin).f(vmax);
  withParams(q, n, tokens, parms);
}
RtVoid RiTrimCurve(RtInt nloops, RtInt ncurves[], RtInt order[], RtFloat knot[], RtFloat min[],
                   RtFloat max[], RtInt n[], RtFloat u[], RtFloat v[], RtFloat w[]) {
  const size_t curves = sum(ncurves, nloops);
  size_t knots = 0, points = 0;
  for (size_t k = 0; k < curves; ++k) {
    knots += size_t(std::max(0, order[k] + n[k]));
    points += size_t(std::max(0, n[k]));
  }
  Req q("TrimCurve");
  q.ia(ncurves, size_t(nloops)).ia(order, curves).fa(knot, knots).fa(min, curves).fa(max, curves);
  q.ia(n, curves).fa(u, points).fa(v, points).fa(w, points);
  emit(q.r);
}

#define QUADRIC(Fn, ReqName, Args, Pass, Build) \
  RtVoid Fn Args {                              \
    VarArgs va;                                 \
    {                                           \
      va_list ap;                               \
      va_start(ap, tmax);                       \
      collect(ap, va);                          \
      va_end(ap);                               \
    }                                           \
    Fn##V Pass;                                 \
  }
RtVoid RiSphereV(RtFloat radius, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt n,
                 RtToken tokens[], RtPointer parms[]) {
  Req q("Sphere");
  q.f(radius).f(zmin).f(zmax).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiSphere, "Sphere", (RtFloat radius, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...),
        (radius, zmin, zmax, tmax, va.n(), va.t(), va.v()), )
RtVoid RiConeV(RtFloat height, RtFloat radius, RtFloat tmax, RtInt n, RtToken tokens[],
               RtPointer parms[]) {
  Req q("Cone");
  q.f(height).f(radius).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiCone, "Cone", (RtFloat height, RtFloat radius, RtFloat tmax, ...),
        (height, radius, tmax, va.n(), va.t(), va.v()), )
RtVoid RiCylinderV(RtFloat radius, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt n,
                   RtToken tokens[], RtPointer parms[]) {
  Req q("Cylinder");
  q.f(radius).f(zmin).f(zmax).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiCylinder, "Cylinder", (RtFloat radius, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...),
        (radius, zmin, zmax, tmax, va.n(), va.t(), va.v()), )
RtVoid RiHyperboloidV(RtPoint p1, RtPoint p2, RtFloat tmax, RtInt n, RtToken tokens[],
                      RtPointer parms[]) {
  Req q("Hyperboloid");
  q.f(p1[0]).f(p1[1]).f(p1[2]).f(p2[0]).f(p2[1]).f(p2[2]).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiHyperboloid, "Hyperboloid", (RtPoint p1, RtPoint p2, RtFloat tmax, ...),
        (p1, p2, tmax, va.n(), va.t(), va.v()), )
RtVoid RiParaboloidV(RtFloat rmax, RtFloat zmin, RtFloat zmax, RtFloat tmax, RtInt n,
                     RtToken tokens[], RtPointer parms[]) {
  Req q("Paraboloid");
  q.f(rmax).f(zmin).f(zmax).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiParaboloid, "Paraboloid", (RtFloat rmax, RtFloat zmin, RtFloat zmax, RtFloat tmax, ...),
        (rmax, zmin, zmax, tmax, va.n(), va.t(), va.v()), )
RtVoid RiDiskV(RtFloat height, RtFloat radius, RtFloat tmax, RtInt n, RtToken tokens[],
               RtPointer parms[]) {
  Req q("Disk");
  q.f(height).f(radius).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiDisk, "Disk", (RtFloat height, RtFloat radius, RtFloat tmax, ...),
        (height, radius, tmax, va.n(), va.t(), va.v()), )
RtVoid RiTorusV(RtFloat majrad, RtFloat minrad, RtFloat phimin, RtFloat phimax, RtFloat tmax,
                RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Torus");
  q.f(majrad).f(minrad).f(phimin).f(phimax).f(tmax);
  withParams(q, n, tokens, parms);
}
QUADRIC(RiTorus, "Torus",
        (RtFloat majrad, RtFloat minrad, RtFloat phimin, RtFloat phimax, RtFloat tmax, ...),
        (majrad, minrad, phimin, phimax, tmax, va.n(), va.t(), va.v()), )

RtVoid RiPoints(RtInt npoints, ...) {
  VARARGS(npoints);
  RiPointsV(npoints, va.n(), va.t(), va.v());
}
RtVoid RiPointsV(RtInt npoints, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Points");
  q.i(npoints);
  if (!ctx("RiPoints")) return;
  addParams(q.r, n, tokens, parms);
  q.r.args.clear();
  emit(q.r);
}
RtVoid RiCurves(RtToken type, RtInt ncurves, RtInt nvertices[], RtToken wrap, ...) {
  VARARGS(wrap);
  RiCurvesV(type, ncurves, nvertices, wrap, va.n(), va.t(), va.v());
}
RtVoid RiCurvesV(RtToken type, RtInt ncurves, RtInt nvertices[], RtToken wrap, RtInt n,
                 RtToken tokens[], RtPointer parms[]) {
  Req q("Curves");
  q.s(type).ia(nvertices, size_t(ncurves)).s(wrap);
  withParams(q, n, tokens, parms);
}
RtVoid RiSubdivisionMesh(RtToken scheme, RtInt nfaces, RtInt nvertices[], RtInt vertices[],
                         RtInt ntags, RtToken tags[], RtInt nargs[], RtInt intargs[],
                         RtFloat floatargs[], ...) {
  VARARGS(floatargs);
  RiSubdivisionMeshV(scheme, nfaces, nvertices, vertices, ntags, tags, nargs, intargs, floatargs,
                     va.n(), va.t(), va.v());
}
RtVoid RiSubdivisionMeshV(RtToken scheme, RtInt nfaces, RtInt nvertices[], RtInt vertices[],
                          RtInt ntags, RtToken tags[], RtInt nargs[], RtInt intargs[],
                          RtFloat floatargs[], RtInt n, RtToken tokens[], RtPointer parms[]) {
  size_t nint = 0, nflt = 0;
  for (RtInt k = 0; nargs && k < ntags; ++k) {
    nint += size_t(std::max(0, nargs[2 * k]));
    nflt += size_t(std::max(0, nargs[2 * k + 1]));
  }
  Req q("SubdivisionMesh");
  q.s(scheme).ia(nvertices, size_t(nfaces)).ia(vertices, sum(nvertices, nfaces));
  q.sa(tags, size_t(std::max(0, ntags))).ia(nargs, size_t(2 * std::max(0, ntags)));
  q.ia(intargs, nint).fa(floatargs, nflt);
  withParams(q, n, tokens, parms);
}
RtVoid RiBlobby(RtInt nleaf, RtInt ncode, RtInt code[], RtInt nflt, RtFloat flt[], RtInt nstr,
                RtToken str[], ...) {
  VARARGS(str);
  RiBlobbyV(nleaf, ncode, code, nflt, flt, nstr, str, va.n(), va.t(), va.v());
}
RtVoid RiBlobbyV(RtInt nleaf, RtInt ncode, RtInt code[], RtInt nflt, RtFloat flt[], RtInt nstr,
                 RtToken str[], RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("Blobby");
  q.i(nleaf).ia(code, size_t(std::max(0, ncode))).fa(flt, size_t(std::max(0, nflt)));
  q.sa(str, size_t(std::max(0, nstr)));
  withParams(q, n, tokens, parms);
}
namespace {
// Nesting of user subdivide functions (a Subdivide that calls RiProcedural ...).
int gUserProceduralDepth = 0;
constexpr int kMaxUserProceduralDepth = 64;

void emitProcedural(const char* kind, RtPointer data, const float* bound) {
  char** s = static_cast<char**>(data);
  if (!s) {
    riError(RIE_MISSINGDATA, RIE_ERROR, std::string("RiProcedural ") + kind + ": no data");
    return;
  }
  Req q("Procedural");
  q.s(kind).sa(s, std::strcmp(kind, "DelayedReadArchive") == 0 ? 1 : 2).fa(bound, 6);
  emit(q.r);
}

void emitBuiltinProcedural(const char* kind, RtPointer data) {
  if (!ctx(kind)) return;
  const float everywhere[6] = {-1e38f, 1e38f, -1e38f, 1e38f, -1e38f, 1e38f};
  emitProcedural(kind, data, everywhere);
}
}  // namespace

RtVoid RiProcedural(RtPointer data, RtBound bound, RtProcSubdivFunc subdivfunc,
                    RtProcFreeFunc freefunc) {
  Context* c = ctx("RiProcedural");
  if (!c) return;
  const char* kind = subdivfunc == RiProcDelayedReadArchive ? "DelayedReadArchive"
                     : subdivfunc == RiProcRunProgram       ? "RunProgram"
                     : subdivfunc == RiProcDynamicLoad      ? "DynamicLoad"
                                                            : nullptr;
  if (kind) {
    // The renderer expands (or culls) it; RIB output keeps the request.
    emitProcedural(kind, data, bound);
  } else if (subdivfunc) {
    // A user function runs now (RIB output cannot hold it), with the detail the graphics state
    // computes for the bound (RI_INFINITY when writing RIB); one outside the view is skipped.
    float detail = float(RI_INFINITY);
    const float everywhere[6] = {-1e38f, 1e38f, -1e38f, 1e38f, -1e38f, 1e38f};
    const bool visible = c->out->proceduralDetail(bound ? bound : everywhere, &detail);
    if (gUserProceduralDepth >= kMaxUserProceduralDepth) {
      riError(RIE_NESTING, RIE_ERROR,
              "RiProcedural: procedurals nested more than " +
                  std::to_string(kMaxUserProceduralDepth) + " deep (recursive subdivide?)");
    } else if (visible) {
      ++gUserProceduralDepth;
      subdivfunc(data, detail);
      --gUserProceduralDepth;
    }
  }
  if (freefunc) freefunc(data);
}
RtVoid RiSolidBegin(RtToken op) {
  Req q("SolidBegin");
  q.s(op);
  emit(q.r);
}
RtVoid RiSolidEnd(void) {
  simple("SolidEnd");
}
RtObjectHandle RiObjectBegin(void) {
  Context* c = ctx("RiObjectBegin");
  if (!c) return nullptr;
  const int seq = c->nextObject++;
  Req q("ObjectBegin");
  q.i(seq);
  emit(q.r);
  return reinterpret_cast<RtObjectHandle>(intptr_t(seq));
}
RtVoid RiObjectEnd(void) {
  simple("ObjectEnd");
}
RtVoid RiObjectInstance(RtObjectHandle h) {
  Req q("ObjectInstance");
  q.i(int(reinterpret_cast<intptr_t>(h)));
  emit(q.r);
}
RtVoid RiMotionBegin(RtInt n, ...) {
  std::vector<RtFloat> t;
  va_list ap;
  va_start(ap, n);
  for (RtInt k = 0; k < n; ++k) t.push_back(RtFloat(va_arg(ap, double)));
  va_end(ap);
  RiMotionBeginV(n, t.data());
}
RtVoid RiMotionBeginV(RtInt n, RtFloat times[]) {
  Req q("MotionBegin");
  q.fa(times, size_t(std::max(0, n)));
  emit(q.r);
}
RtVoid RiMotionEnd(void) {
  simple("MotionEnd");
}

RtVoid RiMakeTexture(char* pic, char* tex, RtToken swrap, RtToken twrap, RtFilterFunc f, RtFloat sw,
                     RtFloat tw, ...) {
  VARARGS(tw);
  RiMakeTextureV(pic, tex, swrap, twrap, f, sw, tw, va.n(), va.t(), va.v());
}
RtVoid RiMakeTextureV(char* pic, char* tex, RtToken swrap, RtToken twrap, RtFilterFunc f,
                      RtFloat sw, RtFloat tw, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("MakeTexture");
  q.s(pic).s(tex).s(swrap).s(twrap).s(filterOrBox(f, "RiMakeTexture")).f(sw).f(tw);
  withParams(q, n, tokens, parms);
}
RtVoid RiMakeBump(char* pic, char* tex, RtToken swrap, RtToken twrap, RtFilterFunc f, RtFloat sw,
                  RtFloat tw, ...) {
  VARARGS(tw);
  RiMakeBumpV(pic, tex, swrap, twrap, f, sw, tw, va.n(), va.t(), va.v());
}
RtVoid RiMakeBumpV(char* pic, char* tex, RtToken swrap, RtToken twrap, RtFilterFunc f, RtFloat sw,
                   RtFloat tw, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("MakeBump");
  q.s(pic).s(tex).s(swrap).s(twrap).s(filterOrBox(f, "RiMakeBump")).f(sw).f(tw);
  withParams(q, n, tokens, parms);
}
RtVoid RiMakeLatLongEnvironment(char* pic, char* tex, RtFilterFunc f, RtFloat sw, RtFloat tw, ...) {
  VARARGS(tw);
  RiMakeLatLongEnvironmentV(pic, tex, f, sw, tw, va.n(), va.t(), va.v());
}
RtVoid RiMakeLatLongEnvironmentV(char* pic, char* tex, RtFilterFunc f, RtFloat sw, RtFloat tw,
                                 RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("MakeLatLongEnvironment");
  q.s(pic).s(tex).s(filterOrBox(f, "RiMakeLatLongEnvironment")).f(sw).f(tw);
  withParams(q, n, tokens, parms);
}
RtVoid RiMakeCubeFaceEnvironment(char* px, char* nx, char* py, char* ny, char* pz, char* nz,
                                 char* tex, RtFloat fov, RtFilterFunc f, RtFloat sw, RtFloat tw,
                                 ...) {
  VARARGS(tw);
  RiMakeCubeFaceEnvironmentV(px, nx, py, ny, pz, nz, tex, fov, f, sw, tw, va.n(), va.t(), va.v());
}
RtVoid RiMakeCubeFaceEnvironmentV(char* px, char* nx, char* py, char* ny, char* pz, char* nz,
                                  char* tex, RtFloat fov, RtFilterFunc f, RtFloat sw, RtFloat tw,
                                  RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("MakeCubeFaceEnvironment");
  q.s(px).s(nx).s(py).s(ny).s(pz).s(nz).s(tex).f(fov);
  q.s(filterOrBox(f, "RiMakeCubeFaceEnvironment")).f(sw).f(tw);
  withParams(q, n, tokens, parms);
}
RtVoid RiMakeShadow(char* pic, char* tex, ...) {
  VARARGS(tex);
  RiMakeShadowV(pic, tex, va.n(), va.t(), va.v());
}
RtVoid RiMakeShadowV(char* pic, char* tex, RtInt n, RtToken tokens[], RtPointer parms[]) {
  Req q("MakeShadow");
  q.s(pic).s(tex);
  withParams(q, n, tokens, parms);
}

RtVoid RiErrorHandler(RtErrorHandler handler) {
  gErrorHandler = handler ? handler : RiErrorPrint;
  const char* name = handler == RiErrorIgnore  ? "ignore"
                     : handler == RiErrorPrint ? "print"
                     : handler == RiErrorAbort ? "abort"
                                               : nullptr;
  if (gCurrent && name) {
    Req q("ErrorHandler");
    q.s(name);
    emit(q.r);
  }
}

RtVoid RiArchiveRecord(RtToken type, char* format, ...) {
  Context* c = ctx("RiArchiveRecord");
  if (!c || !format) return;
  va_list ap, ap2;
  va_start(ap, format);
  va_copy(ap2, ap);
  int len = std::vsnprintf(nullptr, 0, format, ap);
  va_end(ap);
  std::string text(size_t(std::max(0, len)), '\0');
  std::vsnprintf(text.data(), text.size() + 1, format, ap2);
  va_end(ap2);
  c->out->archiveRecord(type ? type : "comment", text, SourceLoc{"<api>", ++c->seq});
}

RtVoid RiReadArchive(RtToken name, RtArchiveCallback callback, ...) {
  VARARGS(callback);
  RiReadArchiveV(name, callback, va.n(), va.t(), va.v());
}

namespace {
// Passes an archive's requests to the context's handler and its records to the callback.
class ArchiveForwarder : public RequestHandler {
 public:
  ArchiveForwarder(RequestHandler& out, RtArchiveCallback cb) : out_(out), cb_(cb) {}
  void request(const Request& r) override { out_.request(r); }
  void archiveRecord(const std::string& type, const std::string& text,
                     const SourceLoc& loc) override {
    if (cb_)
      cb_(const_cast<char*>(type.c_str()), const_cast<char*>("%s"), text.c_str());
    else
      out_.archiveRecord(type, text, loc);
  }

 private:
  RequestHandler& out_;
  RtArchiveCallback cb_;
};
}  // namespace

RtVoid RiReadArchiveV(RtToken name, RtArchiveCallback callback, RtInt, RtToken[], RtPointer[]) {
  Context* c = ctx("RiReadArchive");
  if (!c || !name) return;
  if (c->writesRib) {  // RIB output keeps the reference
    Req q("ReadArchive");
    q.s(name);
    emit(q.r);
    return;
  }
  ArchiveForwarder fwd(*c->out, callback);
  Reader reader(fwd);
  reader.declarations() = c->decls;
  reader.setDiagnosticHandler([](const Diagnostic& d) {
    riError(RIE_SYNTAX, d.severity == Severity::Warning ? RIE_WARNING : RIE_ERROR,
            formatDiagnostic(d));
  });
  if (!reader.readFile(name) && reader.errorCount() == 0)
    riError(RIE_NOFILE, RIE_ERROR, std::string("RiReadArchive: cannot read ") + name);
  c->decls = reader.declarations();
}
