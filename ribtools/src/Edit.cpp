// ribtool edit: the notes' ribEdit as a constant-memory RequestHandler filter.
#include <cmath>
#include <cstring>
#include <numbers>

#include "tessera/rib/Tools.h"

namespace tessera::rib {

namespace {
struct Collect : RequestHandler {
  std::vector<Request> requests;
  void request(const Request& r) override { requests.push_back(r); }
};

bool isPrimitiveOrBlock(const std::string& n) {
  static const std::set<std::string> kStop = {"AttributeBegin",
                                              "AttributeEnd",
                                              "TransformBegin",
                                              "TransformEnd",
                                              "ObjectBegin",
                                              "ObjectInstance",
                                              "MotionBegin",
                                              "SolidBegin",
                                              "WorldEnd",
                                              "FrameEnd",
                                              "Polygon",
                                              "GeneralPolygon",
                                              "PointsPolygons",
                                              "PointsGeneralPolygons",
                                              "Patch",
                                              "PatchMesh",
                                              "NuPatch",
                                              "SubdivisionMesh",
                                              "HierarchicalSubdivisionMesh",
                                              "Sphere",
                                              "Cone",
                                              "Cylinder",
                                              "Hyperboloid",
                                              "Paraboloid",
                                              "Disk",
                                              "Torus",
                                              "Points",
                                              "Curves",
                                              "Blobby",
                                              "Procedural",
                                              "Procedural2",
                                              "Geometry",
                                              "ReadArchive",
                                              "Volume"};
  return kStop.count(n) != 0;
}

constexpr size_t kMaxHeld = 256;  // bounds the memory of a block start awaiting its name

using M = float[16];
void mul(const float* a, const float* b, float* out) {  // out = a * b (row vectors)
  float r[16];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a[i * 4 + k] * b[k * 4 + j];
      r[i * 4 + j] = s;
    }
  std::memcpy(out, r, sizeof r);
}
void identity(float* m) {
  for (int k = 0; k < 16; ++k) m[k] = (k % 5 == 0) ? 1.f : 0.f;
}
}  // namespace

bool parseRibText(const std::string& text, std::vector<Request>* out, std::string* error) {
  Collect c;
  Reader r(c);
  std::string msgs;
  r.setDiagnosticHandler([&](const Diagnostic& d) { msgs += d.message + "; "; });
  r.setExpandArchives(false);
  bool ok = r.readString(text, "<command line>");
  if (!ok) {
    *error = msgs;
    return false;
  }
  *out = std::move(c.requests);
  return true;
}

EditFilter::EditFilter(RequestHandler& out, EditOptions opt) : out_(out), opt_(std::move(opt)) {
  identity(ctm_.m);
}

void EditFilter::emit(const Request& r) {
  out_.request(r);
}

void EditFilter::archiveRecord(const std::string& type, const std::string& text,
                               const SourceLoc& loc) {
  if (dropTo_ >= 0) return;
  if (holding_) flushHeld();
  out_.archiveRecord(type, text, loc);
}

void EditFilter::flushHeld() {
  for (const Request& h : held_) process(h);
  held_.clear();
  holding_ = false;
}

void EditFilter::beforeWorld() {
  auto make = [](const char* name) {
    Request r;
    r.name = name;
    r.loc.file = "<edit>";
    return r;
  };
  if (opt_.xres > 0 && !sawFormat_) {
    Request f = make("Format");
    f.args.resize(3);
    f.args[0].kind = f.args[1].kind = Arg::Kind::Int;
    f.args[0].i = opt_.xres;
    f.args[1].i = opt_.yres;
    f.args[2].kind = Arg::Kind::Float;
    f.args[2].f = 1;
    emit(f);
  }
  if (opt_.pixelSamplesX > 0 && !sawPixelSamples_) {
    Request p = make("PixelSamples");
    p.args.resize(2);
    p.args[0].f = opt_.pixelSamplesX;
    p.args[1].f = opt_.pixelSamplesY;
    emit(p);
  }
  if (!opt_.displayName.empty() && !sawDisplay_) {
    Request d = make("Display");
    d.args.resize(3);
    for (auto& a : d.args) a.kind = Arg::Kind::String;
    d.args[0].s = opt_.displayName;
    d.args[1].s = opt_.displayType.empty() ? "file" : opt_.displayType;
    d.args[2].s = opt_.displayMode.empty() ? "rgba" : opt_.displayMode;
    emit(d);
  }
  for (const Request& r : opt_.insertBeforeWorld) emit(r);
  if (!opt_.camera.empty() || opt_.cameraIndex >= 0) {
    const SavedCamera* cam = nullptr;
    if (!opt_.camera.empty()) {
      for (const SavedCamera& c : cameras_)  // the last definition of the name wins
        if (c.name == opt_.camera) cam = &c;
      if (!cam)
        problems_.push_back("camera \"" + opt_.camera + "\" is not defined before WorldBegin");
    } else {
      if (size_t(opt_.cameraIndex) < cameras_.size()) cam = &cameras_[size_t(opt_.cameraIndex)];
      if (!cam)
        problems_.push_back("camera index " + std::to_string(opt_.cameraIndex) +
                            " is not defined before WorldBegin (" +
                            std::to_string(cameras_.size()) + " Camera request(s) in force)");
    }
    if (cam) {
      // Projection first: it resets the transform that the Transform below then sets.
      if (cam->projection) emit(*cam->projection);
      if (cam->screenWindow) emit(*cam->screenWindow);
      if (cam->clipping) emit(*cam->clipping);
      Request t = make("Transform");
      t.args.resize(1);
      t.args[0].kind = Arg::Kind::FloatArray;
      t.args[0].fa.assign(cam->ctm.m, cam->ctm.m + 16);
      emit(t);
    }
  }
}

void EditFilter::identifier(const Request& r, const std::string& name, bool held) {
  // An identifier outside any attribute block names nothing that could be cut out.
  if (depth_ > 0 && (opt_.remove.count(name) || opt_.replace.count(name))) {
    // Drop the block: the held start is discarded; if its start was already written, keep
    // the stream balanced by writing its AttributeEnd.
    const bool started = !held;
    held_.clear();
    holding_ = false;
    if (auto it = opt_.replace.find(name); it != opt_.replace.end()) {
      if (!started) {
        Request b;
        b.name = "AttributeBegin";
        b.loc = r.loc;
        emit(b);
      }
      emit(r);
      Request ra;
      ra.name = "ReadArchive";
      ra.loc = r.loc;
      ra.args.resize(1);
      ra.args[0].kind = Arg::Kind::String;
      ra.args[0].s = it->second;
      emit(ra);
      dropTo_ = depth_ - 1;
      dropEmitEnd_ = true;
      return;
    }
    dropTo_ = depth_ - 1;
    dropEmitEnd_ = started;
    return;
  }
  if (held) flushHeld();
  emit(r);
  if (opt_.matte.count(name)) {
    Request m;
    m.name = "Matte";
    m.loc = r.loc;
    m.args.resize(1);
    m.args[0].kind = Arg::Kind::Int;
    m.args[0].i = 1;
    emit(m);
  }
}

void EditFilter::request(const Request& r) {
  const std::string& n = r.name;
  if (dropTo_ >= 0) {
    if (n == "AttributeBegin")
      ++depth_;
    else if (n == "AttributeEnd") {
      --depth_;
      if (depth_ == dropTo_) {
        dropTo_ = -1;
        if (dropEmitEnd_) emit(r);
      }
    }
    return;
  }
  if (holding_) {
    if (n == "Attribute" && !r.args.empty() && r.args[0].kind == Arg::Kind::String &&
        r.args[0].s == "identifier") {
      if (const Param* p = r.param("name"); p && !p->strings.empty()) {
        identifier(r, p->strings[0], true);
        return;
      }
    }
    if (isPrimitiveOrBlock(n) || held_.size() >= kMaxHeld) {
      flushHeld();
    } else {
      held_.push_back(r);
      return;
    }
  }
  if (n == "AttributeBegin" &&
      (!opt_.remove.empty() || !opt_.replace.empty() || !opt_.matte.empty())) {
    ++depth_;
    holding_ = true;
    held_.push_back(r);
    return;
  }
  if (n == "Attribute" && !r.args.empty() && r.args[0].kind == Arg::Kind::String &&
      r.args[0].s == "identifier") {
    if (const Param* p = r.param("name"); p && !p->strings.empty()) {
      identifier(r, p->strings[0], false);
      return;
    }
  }
  if (n == "AttributeBegin") ++depth_;
  if (n == "AttributeEnd") --depth_;
  process(r);
}

void EditFilter::process(const Request& in) {
  const std::string& n = in.name;
  // Requests held at a block start are replayed here; AttributeBegin depth was counted.
  if (n == "FrameBegin") {
    sawFormat_ = sawDisplay_ = sawPixelSamples_ = false;
    FrameSaved saved;
    saved.ctm = ctm_;
    if (projection_) saved.projection = std::make_unique<Request>(*projection_);
    saved.screenWindow = screenWindow_;
    saved.clipping = clipping_;
    frames_.push_back(std::move(saved));
    emit(in);
    return;
  }
  if (n == "FrameEnd" && !frames_.empty()) {
    // The frame's options and cameras end with it.
    FrameSaved& saved = frames_.back();
    ctm_ = saved.ctm;
    projection_ = std::move(saved.projection);
    screenWindow_ = saved.screenWindow;
    clipping_ = saved.clipping;
    frames_.pop_back();
    while (!cameras_.empty() && cameras_.back().frameDepth > frames_.size()) cameras_.pop_back();
  }
  if (n == "WorldBegin") {
    beforeWorld();
    inWorld_ = true;
    emit(in);
    if (opt_.shadingRate > 0) {
      Request s;
      s.name = "ShadingRate";
      s.loc = in.loc;
      s.args.resize(1);
      s.args[0].f = opt_.shadingRate;
      emit(s);
    }
    return;
  }
  if (n == "WorldEnd") {
    inWorld_ = false;
    sawFormat_ = sawDisplay_ = sawPixelSamples_ = false;
    identity(ctm_.m);
    ctmStack_.clear();
    emit(in);
    return;
  }
  if (!inWorld_) {
    // Track the camera transform (pre-world CTM) for --camera.
    float t[16];
    identity(t);
    bool concat = false;
    if (n == "Identity")
      identity(ctm_.m);
    else if (n == "Transform")
      std::memcpy(ctm_.m, in.args[0].fa.data(), sizeof t);
    else if (n == "ConcatTransform") {
      std::memcpy(t, in.args[0].fa.data(), sizeof t);
      concat = true;
    } else if (n == "Translate") {
      t[12] = in.f(0);
      t[13] = in.f(1);
      t[14] = in.f(2);
      concat = true;
    } else if (n == "Scale") {
      t[0] = in.f(0);
      t[5] = in.f(1);
      t[10] = in.f(2);
      concat = true;
    } else if (n == "Rotate") {
      double a = in.f(0) * std::numbers::pi / 180, x = in.f(1), y = in.f(2), z = in.f(3);
      double len = std::sqrt(x * x + y * y + z * z);
      if (len > 0) {
        x /= len, y /= len, z /= len;
        double c = std::cos(a), s = std::sin(a), C = 1 - c;
        // Row-vector convention: the transpose of the column-vector rotation matrix.
        double r[9] = {x * x * C + c,     x * y * C + z * s, x * z * C - y * s,
                       y * x * C - z * s, y * y * C + c,     y * z * C + x * s,
                       z * x * C + y * s, z * y * C - x * s, z * z * C + c};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) t[i * 4 + j] = float(r[i * 3 + j]);
        concat = true;
      }
    } else if (n == "Projection") {
      projection_ = std::make_unique<Request>(in);
      identity(ctm_.m);
    } else if (n == "TransformBegin" || n == "AttributeBegin") {
      ctmStack_.push_back(ctm_);
    } else if ((n == "TransformEnd" || n == "AttributeEnd") && !ctmStack_.empty()) {
      ctm_ = ctmStack_.back();
      ctmStack_.pop_back();
    } else if ((n == "Skew" || n == "Perspective") && !opt_.camera.empty()) {
      problems_.push_back(in.loc.file + ":" + std::to_string(in.loc.line) + ": " + n +
                          " in the camera transform is not supported by --camera (ignored)");
    } else if (n == "ScreenWindow") {
      screenWindow_ = std::make_shared<Request>(in);
    } else if (n == "Clipping") {
      clipping_ = std::make_shared<Request>(in);
    } else if (n == "Camera" && !in.args.empty()) {
      SavedCamera c;
      c.name = in.args[0].s;
      c.ctm = ctm_;
      if (projection_) c.projection = std::make_shared<Request>(*projection_);
      c.screenWindow = screenWindow_;
      c.clipping = clipping_;
      c.frameDepth = frames_.size();
      cameras_.push_back(std::move(c));
    }
    if (concat) mul(t, ctm_.m, ctm_.m);
  }
  if (n == "Format") {
    sawFormat_ = true;
    if (opt_.xres > 0) {
      Request r = in;
      r.args[0].i = opt_.xres;
      r.args[1].i = opt_.yres;
      emit(r);
      return;
    }
  } else if (n == "PixelSamples") {
    sawPixelSamples_ = true;
    if (opt_.pixelSamplesX > 0) {
      Request r = in;
      r.args[0].f = opt_.pixelSamplesX;
      r.args[1].f = opt_.pixelSamplesY;
      emit(r);
      return;
    }
  } else if (n == "Display") {
    const bool primary = in.args[0].s.empty() || in.args[0].s[0] != '+';
    if (primary) sawDisplay_ = true;
    if (primary &&
        (!opt_.displayName.empty() || !opt_.displayType.empty() || !opt_.displayMode.empty())) {
      Request r = in;
      if (!opt_.displayName.empty()) r.args[0].s = opt_.displayName;
      if (!opt_.displayType.empty()) r.args[1].s = opt_.displayType;
      if (!opt_.displayMode.empty()) r.args[2].s = opt_.displayMode;
      emit(r);
      return;
    }
  } else if (n == "ShadingRate" && opt_.shadingRate > 0) {
    Request r = in;
    r.args[0].f = opt_.shadingRate;
    emit(r);
    return;
  } else if ((n == "Surface" || n == "Displacement" || n == "LightSource" ||
              n == "AreaLightSource" || n == "Atmosphere" || n == "Interior" || n == "Exterior" ||
              n == "Imager" || n == "Deformation") &&
             (!opt_.shaderSwap.empty() || !opt_.shaderParams.empty())) {
    Request r = in;
    bool changed = false;
    if (auto it = opt_.shaderParams.find(r.args[0].s); it != opt_.shaderParams.end()) {
      for (const Param& p : it->second) {
        bool replaced = false;
        for (Param& q : r.params)
          if (q.name == p.name) {
            q = p;
            replaced = true;
          }
        if (!replaced) r.params.push_back(p);
      }
      changed = true;
    }
    if (auto it = opt_.shaderSwap.find(r.args[0].s); it != opt_.shaderSwap.end()) {
      r.args[0].s = it->second;
      changed = true;
    }
    if (changed) {
      emit(r);
      return;
    }
  }
  emit(in);
}

void EditFilter::finish() {
  if (holding_) flushHeld();
}

}  // namespace tessera::rib
