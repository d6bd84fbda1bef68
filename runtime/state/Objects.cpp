// Retained objects (ObjectBegin/ObjectEnd/ObjectInstance), the route every primitive takes
// into the world or an object definition, and CoordSysTransform to the camera's spaces.
#include <algorithm>

#include "runtime/state/Camera.h"
#include "runtime/state/GraphicsState.h"

namespace tessera::state {
namespace {

std::string handleText(const rib::Arg& a) {
  switch (a.kind) {
    case rib::Arg::Kind::Int:
      return std::to_string(a.i);
    case rib::Arg::Kind::Float:
      return std::to_string(int(a.f));
    case rib::Arg::Kind::String:
      return a.s;
    default:
      return "";
  }
}

}  // namespace

void GraphicsState::objectBegin(const rib::Request& r) {
  if (!definingObject_.empty()) {
    report(rib::Severity::Error, r,
           "ObjectBegin inside the definition of object \"" + definingObject_ + "\"");
    return;
  }
  std::string handle = r.args.empty() ? std::to_string(++objectSequence_) : handleText(r.args[0]);
  if (handle.empty()) {
    report(rib::Severity::Error, r, "ObjectBegin expects an integer or string handle");
    return;
  }
  // The object is defined in its own space: its primitives keep transforms relative to it.
  blocks_.push_back('O');
  pushTransform(Matrix::identity());
  attributes_.push_back(std::make_shared<Attributes>(*attributes_.back()));
  definingObject_ = handle;
  defining_ = ObjectDefinition{};
  defining_.loc = r.loc;
}

void GraphicsState::objectEnd(const rib::Request& r) {
  if (blocks_.empty() || blocks_.back() != 'O' || definingObject_.empty()) {
    report(rib::Severity::Error, r, "ObjectEnd without a matching ObjectBegin");
    return;
  }
  blocks_.pop_back();
  popTransform();
  attributes_.pop_back();
  // RISpec: an object defined inside a world block is valid until its WorldEnd; one defined
  // outside persists until its enclosing FrameEnd (or the end of the stream).
  const size_t frames = size_t(std::count(blocks_.begin(), blocks_.end(), 'F'));
  if (inWorld_)
    worldObjects_.push_back(definingObject_);
  else if (frames > 0)
    frameObjects_.push_back({frames, definingObject_});
  endedObjects_.erase(definingObject_);
  objects_[definingObject_] = std::move(defining_);
  defining_ = ObjectDefinition{};
  definingObject_.clear();
}

void GraphicsState::endWorldObjects() {
  for (const std::string& handle : worldObjects_) {
    auto it = objects_.find(handle);
    if (it == objects_.end()) continue;
    endedObjects_[handle] = {it->second.loc, "world"};
    objects_.erase(it);
  }
  worldObjects_.clear();
}

void GraphicsState::endFrameObjects() {
  // Called after the frame's block was popped: objects of deeper frames end.
  const size_t frames = size_t(std::count(blocks_.begin(), blocks_.end(), 'F'));
  while (!frameObjects_.empty() && frameObjects_.back().first > frames) {
    auto it = objects_.find(frameObjects_.back().second);
    if (it != objects_.end()) {
      endedObjects_[it->first] = {it->second.loc, "frame"};
      objects_.erase(it);
    }
    frameObjects_.pop_back();
  }
}

void GraphicsState::objectInstance(const rib::Request& r) {
  std::string handle = r.args.empty() ? std::string() : handleText(r.args[0]);
  auto it = objects_.find(handle);
  if (it == objects_.end()) {
    auto ended = endedObjects_.find(handle);
    if (ended != endedObjects_.end()) {
      const rib::SourceLoc& d = ended->second.first;
      const std::string& block = ended->second.second;
      report(rib::Severity::Error, r,
             "ObjectInstance: object \"" + handle + "\" was defined inside an earlier " + block +
                 " block (" + d.file + ":" + std::to_string(d.line) + ") and ended with its " +
                 (block == "world" ? "WorldEnd; define it before WorldBegin"
                                   : "FrameEnd; define it outside the frame") +
                 " to reuse it");
      return;
    }
    report(rib::Severity::Error, r, "ObjectInstance: unknown object \"" + handle + "\"");
    return;
  }
  if (handle == definingObject_) {
    report(rib::Severity::Error, r,
           "ObjectInstance of object \"" + handle + "\" inside its own definition");
    return;
  }
  const MovingTransform& moving = movingTransforms_.back();
  for (const ObjectDefinition::Item& item : it->second.items) {
    // object -> definition, then definition -> the current space at ObjectInstance.
    Matrix m = item.objectToDefinition * transforms_.back();
    std::vector<float> times = item.times;
    std::vector<Matrix> samples;
    if (!item.objectToDefinitionSamples.empty() && !moving.samples.empty() &&
        item.times == moving.times) {
      for (size_t k = 0; k < times.size(); ++k)
        samples.push_back(item.objectToDefinitionSamples[k] * moving.samples[k]);
    } else if (!item.objectToDefinitionSamples.empty()) {
      for (const Matrix& s : item.objectToDefinitionSamples)
        samples.push_back(s * transforms_.back());
    } else if (!moving.samples.empty()) {
      // Instanced into a moving coordinate system.
      times = moving.times;
      for (const Matrix& s : moving.samples) samples.push_back(item.objectToDefinition * s);
      if (!item.deformation.empty() && item.times != moving.times)
        times = item.times, samples.clear();
    }
    rib::Request req = item.request;
    req.loc = r.loc;  // diagnostics name the instance
    std::vector<rib::Request> deformation = item.deformation;
    addGeometrySamples(req, m, std::move(times), std::move(samples), std::move(deformation), &item,
                       handle);
  }
}

void GraphicsState::addGeometrySamples(const rib::Request& r, const Matrix& transform,
                                       std::vector<float> times, std::vector<Matrix> samples,
                                       std::vector<rib::Request> deformation,
                                       const ObjectDefinition::Item* fromObject,
                                       const std::string& objectHandle) {
  if (!definingObject_.empty()) {
    ObjectDefinition::Item item;
    item.request = r;
    item.objectToDefinition = transform;
    item.times = std::move(times);
    item.objectToDefinitionSamples = std::move(samples);
    item.deformation = std::move(deformation);
    // Basis inside the object applies to its patches wherever it is instanced.
    const Attributes& a = fromObject ? Attributes() : *attributes_.back();
    item.ubasis = fromObject ? fromObject->ubasis : a.ubasis;
    item.vbasis = fromObject ? fromObject->vbasis : a.vbasis;
    item.ustep = fromObject ? fromObject->ustep : a.ustep;
    item.vstep = fromObject ? fromObject->vstep : a.vstep;
    defining_.items.push_back(std::move(item));
    return;
  }
  if (!inWorld_) {
    report(rib::Severity::Error, r, r.name + " outside WorldBegin/WorldEnd is ignored");
    return;
  }
  float weight = detailWeight();
  if (weight <= 0) return;  // outside its DetailRange
  auto toCamera = [&](const Matrix& m) { return m * options_.worldToCamera; };
  GeometryItem g;
  g.request = r;
  g.attributes = attributes_.back();
  if (fromObject) {
    const Attributes& cur = *attributes_.back();
    if (cur.ubasis != fromObject->ubasis || cur.vbasis != fromObject->vbasis ||
        cur.ustep != fromObject->ustep || cur.vstep != fromObject->vstep) {
      auto a = std::make_shared<Attributes>(cur);
      a->ubasis = fromObject->ubasis;
      a->vbasis = fromObject->vbasis;
      a->ustep = fromObject->ustep;
      a->vstep = fromObject->vstep;
      g.attributes = std::move(a);
    }
  }
  g.objectToCamera = toCamera(transform);
  g.times = std::move(times);
  for (const Matrix& s : samples) g.objectToCameraSamples.push_back(toCamera(s));
  g.deformation = std::move(deformation);
  g.detailWeight = weight;
  g.objectHandle = objectHandle;
  if (!g.objectToCameraSamples.empty() || !g.deformation.empty())
    warnOnce(r, "motion blur",
             "motion blur is not rendered yet (primitives are rendered at shutter open)");
  world_.geometry.push_back(std::move(g));
}

bool GraphicsState::coordSysTransformBuiltin(const std::string& name) {
  if (name == "object") return true;  // the current space is the object space: no change
  if (name != "raster" && name != "NDC" && name != "screen") return false;
  Camera cam = Camera::fromOptions(options_);
  Matrix cameraToSpace = name == "raster" ? cam.cameraToRaster
                         : name == "NDC"  ? cam.cameraToNdc
                                          : cam.cameraToScreen;
  Matrix spaceToCamera = cameraToSpace.inverse();
  transforms_.back() = inWorld_ ? spaceToCamera * options_.worldToCamera.inverse() : spaceToCamera;
  movingTransforms_.back() = {};
  return true;
}

}  // namespace tessera::state
