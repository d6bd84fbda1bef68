#include "runtime/state/GraphicsState.h"

#include "runtime/state/SearchPath.h"

#include <algorithm>
#include <cstring>
#include <set>

namespace tessera::state {
namespace {

// Every number among the positional arguments, arrays expanded, in order.
std::vector<float> numbers(const rib::Request& r) {
  std::vector<float> out;
  for (const rib::Arg& a : r.args) {
    switch (a.kind) {
      case rib::Arg::Kind::Float:
        out.push_back(a.f);
        break;
      case rib::Arg::Kind::Int:
        out.push_back(float(a.i));
        break;
      case rib::Arg::Kind::FloatArray:
        out.insert(out.end(), a.fa.begin(), a.fa.end());
        break;
      case rib::Arg::Kind::IntArray:
        for (int v : a.ia) out.push_back(float(v));
        break;
      default:
        break;
    }
  }
  return out;
}

// The i-th string among the positional arguments (string arrays count element-wise).
const std::string* stringArg(const rib::Request& r, size_t i) {
  size_t k = 0;
  for (const rib::Arg& a : r.args) {
    if (a.kind == rib::Arg::Kind::String) {
      if (k++ == i) return &a.s;
    } else if (a.kind == rib::Arg::Kind::StringArray) {
      for (const std::string& s : a.sa)
        if (k++ == i) return &s;
    }
  }
  return nullptr;
}

const rib::Param* findParam(const rib::ParamList& params, const std::string& name) {
  for (const rib::Param& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

const std::array<float, 16> kBezier = {-1, 3, -3, 1, 3, -6, 3, 0, -3, 3, 0, 0, 1, 0, 0, 0};

std::string argText(const rib::Arg& a) {
  switch (a.kind) {
    case rib::Arg::Kind::Int:
      return std::to_string(a.i);
    case rib::Arg::Kind::Float:
      if (a.f == float(int(a.f))) return std::to_string(int(a.f));
      return std::to_string(a.f);
    case rib::Arg::Kind::String:
      return a.s;
    default:
      return "";
  }
}

}  // namespace

bool basisByName(const std::string& name, std::array<float, 16>* out) {
  static const std::map<std::string, std::array<float, 16>> table = {
      {"bezier", kBezier},
      {"b-spline",
       {-1 / 6.f, 3 / 6.f, -3 / 6.f, 1 / 6.f, 3 / 6.f, -6 / 6.f, 3 / 6.f, 0, -3 / 6.f, 0, 3 / 6.f,
        0, 1 / 6.f, 4 / 6.f, 1 / 6.f, 0}},
      {"catmull-rom",
       {-0.5f, 1.5f, -1.5f, 0.5f, 1, -2.5f, 2, -0.5f, -0.5f, 0, 0.5f, 0, 0, 1, 0, 0}},
      {"hermite", {2, 1, -2, 1, -3, -2, 3, -1, 0, 1, 0, 0, 1, 0, 0, 0}},
      {"power", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}},
  };
  auto it = table.find(name);
  if (it == table.end()) return false;
  *out = it->second;
  return true;
}

Attributes::Attributes() : ubasis(kBezier), vbasis(kBezier) {}

std::array<float, 4> Options::effectiveScreenWindow() const {
  if (screenWindowSet) return screenWindow;
  float a = effectiveFrameAspect();
  if (a >= 1) return {-a, a, -1, 1};
  return {-1, 1, -1 / a, 1 / a};
}

GraphicsState::GraphicsState(WorldRenderer* renderer, DiagnosticSink diagnostics)
    : renderer_(renderer), diagnostics_(std::move(diagnostics)) {
  attributes_.push_back(std::make_shared<Attributes>());
  pushTransform(Matrix::identity());
}

void GraphicsState::report(rib::Severity s, const rib::Request& r, const std::string& message) {
  diagnose(rib::Diagnostic{s, r.loc, message});
}

Attributes& GraphicsState::mutableAttributes() {
  // Copy on write: primitives keep shared snapshots of the attributes they were given.
  std::shared_ptr<Attributes>& top = attributes_.back();
  if (top.use_count() > 1) top = std::make_shared<Attributes>(*top);
  return *top;
}

Matrix GraphicsState::currentToCamera() const {
  if (!inWorld_) return transforms_.back();
  return transforms_.back() * options_.worldToCamera;
}

std::shared_ptr<ShaderInstance> GraphicsState::makeShader(const rib::Request& r, size_t nameArg) {
  auto s = std::make_shared<ShaderInstance>();
  const std::string* name = stringArg(r, nameArg);
  if (!name) {
    report(rib::Severity::Error, r, r.name + " needs a shader name");
    return nullptr;
  }
  s->name = *name;
  s->params = r.params;
  s->shaderToCamera = currentToCamera();
  s->loc = r.loc;
  return s;
}

void GraphicsState::addGeometry(const rib::Request& r) {
  if (!definingObject_.empty() || !movingTransforms_.back().samples.empty() || hasDetailRange()) {
    addGeometrySamples(r, transforms_.back(), movingTransforms_.back().times,
                       movingTransforms_.back().samples, {});
    return;
  }
  if (!inWorld_) {
    report(rib::Severity::Error, r, r.name + " outside WorldBegin/WorldEnd is ignored");
    return;
  }
  GeometryItem g;
  g.request = r;
  g.attributes = attributes_.back();
  g.objectToCamera = currentToCamera();
  world_.geometry.push_back(std::move(g));
}

void GraphicsState::handleOption(const rib::Request& r) {
  const std::string* name = stringArg(r, 0);
  if (!name) return;
  rib::ParamList& store = options_.user[*name];
  for (const rib::Param& p : r.params) {
    auto it = std::find_if(store.begin(), store.end(),
                           [&](const rib::Param& q) { return q.name == p.name; });
    if (it != store.end())
      *it = p;
    else
      store.push_back(p);
  }
  if (*name == "searchpath") {
    // '&' is the previous value, '@' the default (kept: each consumer knows its defaults).
    for (const rib::Param& p : r.params) {
      if (p.strings.empty()) continue;
      std::string v = expandSearchPath(p.strings[0], options_.searchPath(p.name));
      options_.searchPaths[p.name] = v;
      if (p.name == "shader") options_.shaderPath = v;
    }
  }
}

void GraphicsState::handleAttribute(const rib::Request& r) {
  const std::string* name = stringArg(r, 0);
  if (!name) return;
  Attributes& a = mutableAttributes();
  rib::ParamList& store = a.user[*name];
  const Matrix toCamera = currentToCamera();
  for (rib::Param p : r.params) {
    // Geometric values are given in the current space of the Attribute call; attribute()
    // returns them in "current" (camera) space, where shading happens.
    if (auto g = geometric(p.decl.type))
      toCamera.transformTriples(*g, p.floats.data(), p.floats.size() / 3);
    auto it = std::find_if(store.begin(), store.end(),
                           [&](const rib::Param& q) { return q.name == p.name; });
    if (it != store.end())
      *it = p;
    else
      store.push_back(p);
  }
  if (*name == "displacementbound") {
    if (const rib::Param* p = findParam(r.params, "sphere"); p && !p->floats.empty())
      a.displacementBound = p->floats[0];
  } else if (*name == "identifier") {
    if (const rib::Param* p = findParam(r.params, "name"); p && !p->strings.empty())
      a.identifier = p->strings[0];
  }
}

void GraphicsState::request(const rib::Request& r) {
  const std::string& n = r.name;
  if (aborted_) return;              // ErrorHandler "abort" without an abort handler
  if (interceptRequest(r)) return;   // motion blocks, objects, detail, ErrorHandler (Motion.cpp)
  if (proceduralRequest(r)) return;  // Procedural expansion (Procedural.cpp)
  std::vector<float> v = numbers(r);
  auto need = [&](size_t count) {
    if (v.size() >= count) return true;
    report(rib::Severity::Error, r,
           n + " expects " + std::to_string(count) + " numbers, got " + std::to_string(v.size()));
    return false;
  };

  // ---- Blocks ----
  if (n == "FrameBegin") {
    savedOptions_.push_back(options_);
    blocks_.push_back('F');
    frameNumber_ = v.empty() ? frameNumber_ + 1 : int(v[0]);
    pushTransform(transforms_.back());
    attributes_.push_back(std::make_shared<Attributes>(*attributes_.back()));
  } else if (n == "FrameEnd") {
    if (blocks_.empty() || blocks_.back() != 'F') {
      report(rib::Severity::Error, r, "FrameEnd without a matching FrameBegin");
      return;
    }
    blocks_.pop_back();
    endFrameObjects();
    options_ = savedOptions_.back();
    savedOptions_.pop_back();
    popTransform();
    attributes_.pop_back();
  } else if (n == "WorldBegin") {
    if (inWorld_) {
      report(rib::Severity::Error, r, "WorldBegin inside a world block");
      return;
    }
    inWorld_ = true;
    blocks_.push_back('W');
    options_.worldToCamera = transforms_.back();
    pushTransform(Matrix::identity());
    attributes_.push_back(std::make_shared<Attributes>(*attributes_.back()));
    world_.lights.clear();
    world_.geometry.clear();
    coordSysBeforeWorld_ = world_.coordinateSystems;  // the world's own names end with it
    world_.coordinateSystems["camera"] = Matrix::identity();
    world_.coordinateSystems["world"] = options_.worldToCamera;
    lightHandles_.clear();
  } else if (n == "WorldEnd") {
    if (!inWorld_ || blocks_.empty()) {
      report(rib::Severity::Error, r, "WorldEnd without a matching WorldBegin");
      return;
    }
    while (!blocks_.empty() && blocks_.back() != 'W') {
      report(rib::Severity::Warning, r, "block left open at WorldEnd");
      blocks_.pop_back();
      popTransform();
      attributes_.pop_back();
    }
    blocks_.pop_back();
    popTransform();
    attributes_.pop_back();
    inWorld_ = false;
    world_.options = options_;
    world_.frameNumber = frameNumber_;
    if (renderer_) renderer_->renderWorld(world_);
    world_.geometry.clear();
    world_.lights.clear();
    world_.coordinateSystems = coordSysBeforeWorld_;
    scopedCoordSys_.clear();
    endWorldObjects();
  } else if (n == "AttributeBegin") {
    blocks_.push_back('A');
    pushTransform(transforms_.back());
    attributes_.push_back(attributes_.back());  // shared until modified (copy on write)
  } else if (n == "AttributeEnd") {
    if (blocks_.empty() || blocks_.back() != 'A') {
      report(rib::Severity::Error, r, "AttributeEnd without a matching AttributeBegin");
      return;
    }
    blocks_.pop_back();
    popTransform();
    attributes_.pop_back();
  } else if (n == "TransformBegin") {
    blocks_.push_back('T');
    pushTransform(transforms_.back());
    attributes_.push_back(attributes_.back());
  } else if (n == "TransformEnd") {
    if (blocks_.empty() || blocks_.back() != 'T') {
      report(rib::Severity::Error, r, "TransformEnd without a matching TransformBegin");
      return;
    }
    blocks_.pop_back();
    popTransform();
    // Attributes changed inside a transform block persist (only the transform is scoped).
    std::shared_ptr<Attributes> inner = attributes_.back();
    attributes_.pop_back();
    attributes_.back() = inner;
  }
  // ---- Options ----
  else if (n == "Format") {
    if (!need(2)) return;
    options_.xres = std::max(1, int(v[0]));
    options_.yres = std::max(1, int(v[1]));
    options_.pixelAspect = v.size() > 2 && v[2] > 0 ? v[2] : 1.0f;
  } else if (n == "FrameAspectRatio") {
    if (!need(1)) return;
    options_.frameAspect = v[0];
  } else if (n == "ScreenWindow") {
    if (!need(4)) return;
    options_.screenWindowSet = true;
    options_.screenWindow = {v[0], v[1], v[2], v[3]};
  } else if (n == "CropWindow") {
    if (!need(4)) return;
    options_.cropWindow = {std::clamp(v[0], 0.f, 1.f), std::clamp(v[1], 0.f, 1.f),
                           std::clamp(v[2], 0.f, 1.f), std::clamp(v[3], 0.f, 1.f)};
  } else if (n == "Projection") {
    const std::string* type = stringArg(r, 0);
    if (!type) return;
    if (*type == "perspective") {
      options_.projection = "perspective";
      if (const rib::Param* p = findParam(r.params, "fov"); p && !p->floats.empty())
        options_.fov = p->floats[0];
    } else if (*type == "orthographic") {
      options_.projection = "orthographic";
    } else {
      report(rib::Severity::Warning, r, "unknown projection \"" + *type + "\" (orthographic used)");
      options_.projection = "orthographic";
    }
    // The camera transform being built starts over in the new screen space (RISpec 4.1.3).
    transforms_.back() = Matrix::identity();
    movingTransforms_.back() = {};
  } else if (n == "Clipping") {
    if (!need(2)) return;
    options_.nearClip = v[0];
    options_.farClip = v[1];
  } else if (n == "PixelSamples") {
    if (!need(2)) return;
    options_.xsamples = std::max(1.f, v[0]);
    options_.ysamples = std::max(1.f, v[1]);
  } else if (n == "PixelFilter") {
    const std::string* f = stringArg(r, 0);
    if (!f) return;
    // The RISpec's five and PRMan's disk and mitchell: the filters the hider has.
    static const std::set<std::string> known = {"box",  "triangle", "catmull-rom", "gaussian",
                                                "sinc", "disk",     "mitchell"};
    if (!known.count(*f)) {
      report(rib::Severity::Warning, r, "unknown pixel filter \"" + *f + "\" (gaussian used)");
      options_.filter = "gaussian";
    } else {
      options_.filter = *f;
    }
    if (v.size() >= 2) {
      options_.filterWidth[0] = v[0];
      options_.filterWidth[1] = v[1];
    }
  } else if (n == "Exposure") {
    if (!need(2)) return;
    options_.exposureGain = v[0];
    options_.exposureGamma = v[1];
  } else if (n == "Quantize") {
    const std::string* type = stringArg(r, 0);
    if (!type || !need(4)) return;
    QuantizeSpec q{v[0], v[1], v[2], v[3]};
    if (*type == "rgba")
      options_.quantizeRgba = q;
    else if (*type == "z")
      options_.quantizeZ = q;
  } else if (n == "Display") {
    const std::string* name = stringArg(r, 0);
    const std::string* type = stringArg(r, 1);
    const std::string* mode = stringArg(r, 2);
    if (!name || !type || !mode) {
      report(rib::Severity::Error, r, "Display expects name, type and mode");
      return;
    }
    DisplaySpec d{*name, *type, *mode, r.params};
    // A name starting with '+' adds a display; otherwise it replaces the list.
    if (!d.name.empty() && d.name[0] == '+') {
      d.name = d.name.substr(1);
      options_.displays.push_back(d);
    } else {
      options_.displays.assign(1, d);
    }
  } else if (n == "Option") {
    handleOption(r);
  }
  // ---- Transformations ----
  else if (n == "Identity") {
    transforms_.back() = Matrix::identity();
    movingTransforms_.back() = {};
  } else if (n == "Transform") {
    if (!need(16)) return;
    transforms_.back() = Matrix::fromRib(v.data());
    movingTransforms_.back() = {};
  } else if (n == "ConcatTransform") {
    if (!need(16)) return;
    concat(Matrix::fromRib(v.data()));
  } else if (n == "Translate") {
    if (!need(3)) return;
    concat(Matrix::translate(v[0], v[1], v[2]));
  } else if (n == "Rotate") {
    if (!need(4)) return;
    if (v[1] == 0 && v[2] == 0 && v[3] == 0) {
      report(rib::Severity::Error, r, "Rotate about a zero-length axis");
      return;
    }
    concat(Matrix::rotate(v[0], v[1], v[2], v[3]));
  } else if (n == "Scale") {
    if (!need(3)) return;
    concat(Matrix::scale(v[0], v[1], v[2]));
  } else if (n == "Skew") {
    if (!need(7)) return;
    report(rib::Severity::Warning, r, "Skew is not supported yet (ignored)");
  } else if (n == "Perspective") {
    if (!need(1)) return;
    concat(Matrix::perspective(v[0]));
  } else if (n == "CoordinateSystem") {
    const std::string* name = stringArg(r, 0);
    if (name) world_.coordinateSystems[*name] = currentToCamera();
  } else if (n == "CoordSysTransform") {
    const std::string* name = stringArg(r, 0);
    if (!name) return;
    auto it = world_.coordinateSystems.find(*name);
    if (it == world_.coordinateSystems.end() && coordSysTransformBuiltin(*name)) return;
    if (it == world_.coordinateSystems.end()) {
      report(rib::Severity::Error, r, "unknown coordinate system \"" + *name + "\"");
      return;
    }
    // current -> camera := named -> camera, expressed in the stored (pre-world) form.
    transforms_.back() = inWorld_ ? it->second * options_.worldToCamera.inverse() : it->second;
    movingTransforms_.back() = {};
  }
  // ---- Attributes ----
  else if (n == "Color") {
    if (!need(3)) return;
    mutableAttributes().color = {v[0], v[1], v[2]};
  } else if (n == "Opacity") {
    if (!need(3)) return;
    mutableAttributes().opacity = {v[0], v[1], v[2]};
  } else if (n == "Surface") {
    if (auto s = makeShader(r, 0)) mutableAttributes().surface = std::move(s);
  } else if (n == "Displacement") {
    if (auto s = makeShader(r, 0)) mutableAttributes().displacement = std::move(s);
  } else if (n == "Atmosphere") {
    if (auto s = makeShader(r, 0)) mutableAttributes().atmosphere = std::move(s);
  } else if (n == "LightSource" || n == "AreaLightSource") {
    auto s = makeShader(r, 0);
    if (!s) return;
    std::string handle =
        r.args.size() > 1 ? argText(r.args[1]) : std::to_string(world_.lights.size());
    Light l;
    l.index = int(world_.lights.size());
    l.handle = handle;
    l.shader = std::move(s);
    lightHandles_[handle] = l.index;
    world_.lights.push_back(std::move(l));
    Attributes& a = mutableAttributes();
    if (a.lightsOn.size() < world_.lights.size()) a.lightsOn.resize(world_.lights.size(), false);
    a.lightsOn[world_.lights.size() - 1] = true;
    if (n == "AreaLightSource") {
      std::string key = "AreaLightSource";
      if (!warnedOnce_[key]) {
        warnedOnce_[key] = true;
        report(rib::Severity::Warning, r, "AreaLightSource is treated as a plain light source");
      }
    }
  } else if (n == "Illuminate") {
    if (r.args.size() < 2) {
      report(rib::Severity::Error, r, "Illuminate expects a light handle and 0 or 1");
      return;
    }
    std::string handle = argText(r.args[0]);
    auto it = lightHandles_.find(handle);
    if (it == lightHandles_.end()) {
      report(rib::Severity::Error, r, "Illuminate: unknown light \"" + handle + "\"");
      return;
    }
    const rib::Arg& onArg = r.args[1];
    bool on = onArg.kind == rib::Arg::Kind::Int ? onArg.i != 0 : onArg.f != 0;
    Attributes& a = mutableAttributes();
    if (a.lightsOn.size() <= size_t(it->second)) a.lightsOn.resize(it->second + 1, false);
    a.lightsOn[it->second] = on;
  } else if (n == "Sides") {
    if (!need(1)) return;
    mutableAttributes().sides = v[0] == 1 ? 1 : 2;
  } else if (n == "Orientation") {
    const std::string* o = stringArg(r, 0);
    if (!o) return;
    bool currentRH = currentToCamera().determinant3() < 0;
    Attributes& a = mutableAttributes();
    if (*o == "outside")
      a.orientationRH = currentRH;
    else if (*o == "inside")
      a.orientationRH = !currentRH;
    else if (*o == "lh")
      a.orientationRH = false;
    else if (*o == "rh")
      a.orientationRH = true;
    else
      report(rib::Severity::Error, r, "unknown orientation \"" + *o + "\"");
  } else if (n == "ReverseOrientation") {
    Attributes& a = mutableAttributes();
    a.orientationRH = !a.orientationRH;
  } else if (n == "ShadingInterpolation") {
    const std::string* t = stringArg(r, 0);
    if (!t) return;
    if (*t == "constant" || *t == "smooth")
      mutableAttributes().smoothShading = *t == "smooth";
    else
      report(rib::Severity::Error, r,
             "unknown shading interpolation \"" + *t + "\" (constant, smooth)");
  } else if (n == "ShadingRate") {
    if (!need(1)) return;
    mutableAttributes().shadingRate = std::max(v[0], 1e-3f);
  } else if (n == "Basis") {
    // Basis ubasis ustep vbasis vstep; each basis is a name or 16 numbers.
    std::array<float, 16> bases[2];
    int steps[2] = {3, 3};
    size_t ai = 0;
    for (int k = 0; k < 2; ++k) {
      if (ai >= r.args.size()) {
        report(rib::Severity::Error, r, "Basis expects ubasis ustep vbasis vstep");
        return;
      }
      const rib::Arg& b = r.args[ai++];
      if (b.kind == rib::Arg::Kind::String) {
        if (!basisByName(b.s, &bases[k])) {
          report(rib::Severity::Error, r, "unknown basis \"" + b.s + "\"");
          return;
        }
      } else if (b.kind == rib::Arg::Kind::FloatArray && b.fa.size() == 16) {
        std::copy(b.fa.begin(), b.fa.end(), bases[k].begin());
      } else {
        report(rib::Severity::Error, r, "a basis is a name or 16 numbers");
        return;
      }
      if (ai < r.args.size()) {
        const rib::Arg& s = r.args[ai++];
        steps[k] = s.kind == rib::Arg::Kind::Int ? s.i : int(s.f);
      }
    }
    Attributes& a = mutableAttributes();
    a.ubasis = bases[0];
    a.vbasis = bases[1];
    a.ustep = steps[0];
    a.vstep = steps[1];
  } else if (n == "Attribute") {
    handleAttribute(r);
  } else if (n == "Matte" && !v.empty()) {
    mutableAttributes().matte = v[0] != 0;  // read by attribute("Matte")
  } else if (n == "GeometricApproximation" && stringArg(r, 0) && !v.empty()) {
    mutableAttributes().geometricApproximation[*stringArg(r, 0)] = v[0];
  } else if (n == "DepthOfField") {
    // Stored for option("DepthOfField"); no arguments: a pinhole camera again.
    options_.depthOfField = v.size() >= 3 ? std::array<float, 3>{v[0], v[1], v[2]}
                                          : std::array<float, 3>{3.4e38f, 0, 0};
    warnOnce(r, "DepthOfField", "DepthOfField is not rendered yet (option() reads it)");
  }
  // ---- Geometry ----
  else if (n == "Sphere" || n == "Cylinder" || n == "Cone" || n == "Disk" || n == "Paraboloid" ||
           n == "Hyperboloid" || n == "Torus" || n == "Polygon" || n == "GeneralPolygon" ||
           n == "PointsPolygons" || n == "PointsGeneralPolygons" || n == "Patch" ||
           n == "PatchMesh") {
    addGeometry(r);
  }
  // ---- Accepted without effect on rendering here ----
  else if (n == "version" || n == "Declare" || n == "ColorSamples" || n == "Hider" ||
           n == "RelativeDetail" || n == "Detail" || n == "DetailRange" || n == "ErrorHandler" ||
           n == "Shutter" || n == "Imager" || n == "Matte" || n == "GeometricApproximation" ||
           n == "Exterior" || n == "Interior" || n == "TextureCoordinates" || n == "Bound") {
    // No rendering effect yet; the request stream stays valid.
  } else {
    if (!warnedOnce_[n]) {
      warnedOnce_[n] = true;
      report(rib::Severity::Warning, r, n + " is not rendered yet (ignored)");
    }
  }
}

}  // namespace tessera::state
