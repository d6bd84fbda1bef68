// The renderer's graphics state: a RequestHandler that interprets the request stream with the
// RISpec scoping rules (options per frame, attribute and transform stacks) and, at WorldEnd,
// hands the finished world (options, lights, coordinate systems and every geometric
// primitive with its attributes and object -> camera transform) to a WorldRenderer.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/state/Matrix.h"
#include "tessera/rib/Request.h"

namespace tessera::state {

// A RIB parameter type as the geometric type its values transform as, if it is one.
inline std::optional<Matrix::Geometric> geometric(rib::ParamType t) {
  switch (t) {
    case rib::ParamType::Point:
      return Matrix::Geometric::Point;
    case rib::ParamType::Vector:
      return Matrix::Geometric::Vector;
    case rib::ParamType::Normal:
      return Matrix::Geometric::Normal;
    default:
      return std::nullopt;
  }
}

// A shader as called by Surface, LightSource, ...: its name, the parameter list of the call and
// the "shader" coordinate system (the current transformation at the call).
struct ShaderInstance {
  std::string name;
  rib::ParamList params;
  Matrix shaderToCamera;
  rib::SourceLoc loc;
};

struct Light {
  int index = 0;       // position in World::lights
  std::string handle;  // LightSource's sequence number or string handle, as text
  std::shared_ptr<const ShaderInstance> shader;
};

struct DisplaySpec {
  std::string name, type, mode;
  rib::ParamList params;
};

struct QuantizeSpec {
  float one = 0, min = 0, max = 0, ditherAmplitude = 0;
};

struct Options {
  int xres = 640, yres = 480;
  float pixelAspect = 1;
  float frameAspect = 0;  // 0: xres * pixelAspect / yres
  bool screenWindowSet = false;
  std::array<float, 4> screenWindow{-1, 1, -1, 1};  // left right bottom top
  std::string projection = "orthographic";
  float fov = 90;
  float nearClip = 1e-10f, farClip = 1e30f;
  float xsamples = 2, ysamples = 2;
  std::string filter = "gaussian";
  float filterWidth[2] = {2, 2};
  std::array<float, 4> cropWindow{0, 1, 0, 1};  // xmin xmax ymin ymax in NDC
  QuantizeSpec quantizeRgba{255, 0, 255, 0.5f};
  QuantizeSpec quantizeZ{0, 0, 0, 0};
  float exposureGain = 1, exposureGamma = 1;
  std::vector<DisplaySpec> displays;
  std::map<std::string, rib::ParamList> user;  // Option "name" params (merged by token)
  std::string shaderPath = "@";                // Option "searchpath" "shader", ':'-separated
  // Option "searchpath" for every kind ("shader", "texture", "archive", "procedural",
  // "display", ...), '&' already expanded, '@' kept for the consumer's defaults (SearchPath.cpp).
  std::map<std::string, std::string> searchPaths;
  std::string searchPath(const std::string& kind) const;  // "@" when never set
  float shutterOpen = 0, shutterClose = 0;                // Shutter
  float relativeDetail = 1;                               // RelativeDetail
  // DepthOfField fstop, focal length, focal distance (stored for option(); not rendered yet).
  std::array<float, 3> depthOfField{3.4e38f, 0, 0};
  Matrix worldToCamera;  // the CTM at WorldBegin

  float effectiveFrameAspect() const {
    return frameAspect > 0 ? frameAspect : float(xres) * pixelAspect / float(yres);
  }
  // The ScreenWindow in force: as given, else the RISpec default from the frame aspect ratio.
  std::array<float, 4> effectiveScreenWindow() const;
};

struct Attributes {
  std::array<float, 3> color{1, 1, 1}, opacity{1, 1, 1};
  std::shared_ptr<const ShaderInstance> surface, displacement, atmosphere;
  std::vector<bool> lightsOn;  // by light index; missing entries are off
  int sides = 2;
  bool orientationRH = false;  // absolute handedness of the orientation (default "outside" = lh)
  float shadingRate = 1;
  // ShadingInterpolation: false "constant" (the RISpec default: one colour and opacity per
  // micropolygon), true "smooth" (Gouraud across it).
  bool smoothShading = false;
  std::array<float, 16> ubasis, vbasis;  // row-vector basis matrices (default Bezier)
  int ustep = 3, vstep = 3;
  float displacementBound = 0;  // Attribute "displacementbound" "sphere", in object space units
  std::string identifier;
  std::map<std::string, rib::ParamList> user;  // Attribute "name" params
  bool matte = false;                          // Matte (stored for attribute(); not rendered yet)
  std::map<std::string, float> geometricApproximation;  // GeometricApproximation type value
  // Level of detail (Detail.cpp): the Detail bound (object space, xmin xmax ymin ymax zmin zmax)
  // with the object -> camera transform at the Detail request, and DetailRange.
  bool hasDetail = false;
  std::array<float, 6> detailBound{};
  Matrix detailToCamera;
  std::array<float, 4> detailRange{0, 0, 1e38f, 1e38f};  // minvisible lower upper maxvisible
  Attributes();
};

// One geometric primitive request with the state it was given in.
struct GeometryItem {
  rib::Request request;  // the shutter-open (else first) sample of a deforming primitive
  std::shared_ptr<const Attributes> attributes;
  Matrix objectToCamera;  // at the shutter-open (else first) time sample
  // Motion blur (Motion.cpp): empty when the primitive does not move. times[k] is the time of
  // sample k; objectToCameraSamples[k] its transform (transformation blur, also of instances in
  // moving coordinate systems); deformation[k] the request of sample k (deformation blur).
  std::vector<float> times;
  std::vector<Matrix> objectToCameraSamples;
  std::vector<rib::Request> deformation;
  // Level-of-detail weight in (0, 1] (1 outside the fade ranges; Detail.cpp).
  float detailWeight = 1;
  std::string objectHandle;  // the ObjectInstance it came from, if any
};

// A retained object (ObjectBegin/ObjectEnd): its primitives with transforms relative to the
// object's own space (Objects.cpp).
struct ObjectDefinition {
  struct Item {
    rib::Request request;
    Matrix objectToDefinition;
    std::vector<float> times;
    std::vector<Matrix> objectToDefinitionSamples;
    std::vector<rib::Request> deformation;
    std::array<float, 16> ubasis, vbasis;
    int ustep = 3, vstep = 3;
  };
  std::vector<Item> items;
  rib::SourceLoc loc;
};

struct World {
  Options options;
  int frameNumber = 0;
  std::vector<Light> lights;
  std::map<std::string, Matrix> coordinateSystems;  // CoordinateSystem name -> (space -> camera)
  std::vector<GeometryItem> geometry;
  std::string sourceFile;  // the RIB file being read ("-" for stdin)
};

class WorldRenderer {
 public:
  virtual ~WorldRenderer() = default;
  virtual void renderWorld(const World& world) = 0;
};

using DiagnosticSink = std::function<void(const rib::Diagnostic&)>;

// Basis matrices by RISpec name (bezier, b-spline, catmull-rom, hermite, power).
bool basisByName(const std::string& name, std::array<float, 16>* out);

class GraphicsState : public rib::RequestHandler {
 public:
  GraphicsState(WorldRenderer* renderer, DiagnosticSink diagnostics);
  void request(const rib::Request& r) override;

  // Introspection for tests and tools.
  const Options& options() const { return options_; }
  const Attributes& attributes() const { return *attributes_.back(); }
  // Current transformation as (current space -> camera). Before WorldBegin this is the camera
  // transform being built; inside the world block it is object -> world -> camera.
  Matrix currentToCamera() const;
  const Matrix& currentTransform() const { return transforms_.back(); }
  bool inWorld() const { return inWorld_; }
  const World& world() const { return world_; }
  size_t errorCount() const { return errors_; }
  // ErrorHandler policy for the state's and the renderer's diagnostics: "print" (default)
  // reports, "ignore" only counts, "abort" reports and then calls the abort handler (the CLI
  // exits with status 1; without a handler the state ignores every later request).
  enum class ErrorMode { Print, Ignore, Abort };
  ErrorMode errorMode() const { return errorMode_; }
  void setAbortHandler(std::function<void()> h) { abortHandler_ = std::move(h); }
  bool aborted() const { return aborted_; }
  // Routes a diagnostic (e.g. the renderer's) through the ErrorHandler policy.
  void diagnose(const rib::Diagnostic& d);
  const std::map<std::string, ObjectDefinition>& objects() const { return objects_; }
  // Called by the renderer on a GPU failure etc. so the CLI exit status tells.
  void setSourceFile(const std::string& f) { world_.sourceFile = f; }
  // The RI C API's queries (Procedural.cpp): RiTransformPoints, and the detail / view culling
  // of a procedural's bound (also used for the Procedural requests themselves).
  bool transformPoints(const std::string& fromSpace, const std::string& toSpace, size_t n,
                       float* xyz) override;
  bool proceduralDetail(const float bound[6], float* detail) override;
  // A space's (space -> camera) transform at the current state; false if unknown.
  bool spaceToCamera(const std::string& space, Matrix* out) const;
  // Procedurals nest at most this deep (one that emits itself is reported, not followed).
  static constexpr int kMaxProceduralDepth = 32;

 private:
  void report(rib::Severity s, const rib::Request& r, const std::string& message);
  Attributes& mutableAttributes();
  void concat(const Matrix& m);  // also every motion sample of the current transform
  std::shared_ptr<ShaderInstance> makeShader(const rib::Request& r, size_t nameArg);
  void addGeometry(const rib::Request& r);
  void handleOption(const rib::Request& r);
  void handleAttribute(const rib::Request& r);
  // Motion.cpp: handles the requests of the issue-4 state (returns true when it did).
  bool interceptRequest(const rib::Request& r);
  bool hasDetailRange() const;
  // CoordSysTransform to "raster", "NDC", "screen", "object" (Objects.cpp); false if not one.
  bool coordSysTransformBuiltin(const std::string& name);
  void motionBegin(const rib::Request& r);
  void motionEnd(const rib::Request& r);
  bool motionSampleOk(const rib::Request& first, const rib::Request& r, std::string* why) const;
  // Objects.cpp
  void objectBegin(const rib::Request& r);
  void objectEnd(const rib::Request& r);
  void objectInstance(const rib::Request& r);
  // Detail.cpp: the LOD weight of the current primitive; 0 = not rendered.
  float detailWeight() const;
  void detailRequest(const rib::Request& r, const std::vector<float>& v);
  // Geometry with optional motion samples; routed into an open object definition.
  // `transform` and `samples` are in the stored form of transforms_ (inside the world: object
  // -> world). Routed into an open object definition, else into the world.
  void addGeometrySamples(const rib::Request& r, const Matrix& transform, std::vector<float> times,
                          std::vector<Matrix> samples, std::vector<rib::Request> deformation,
                          const ObjectDefinition::Item* fromObject = nullptr,
                          const std::string& objectHandle = {});
  void pushTransform(const Matrix& m);
  void popTransform();
  void warnOnce(const rib::Request& r, const std::string& key, const std::string& message);
  // Procedural.cpp: expands Procedural requests (DelayedReadArchive, RunProgram, DynamicLoad)
  // at once; true when it handled the request (it also watches Declare for nested readers).
  bool proceduralRequest(const rib::Request& r);
  void expandProcedural(const rib::Request& r);
  // Objects.cpp: objects defined inside a world block end with it, those of a frame with it.
  void endWorldObjects();
  void endFrameObjects();

  WorldRenderer* renderer_;
  DiagnosticSink diagnostics_;
  Options options_;
  std::vector<Options> savedOptions_;  // FrameBegin
  std::vector<std::shared_ptr<Attributes>> attributes_;
  std::vector<Matrix> transforms_;
  // Kind of each open block, to match ends with begins: 'F' frame, 'W' world, 'A' attribute,
  // 'T' transform.
  std::vector<char> blocks_;
  std::vector<size_t> attributeDepthAtBlock_;
  bool inWorld_ = false;
  World world_;
  int frameNumber_ = 0;
  std::map<std::string, int> lightHandles_;
  std::map<std::string, bool> warnedOnce_;
  size_t errors_ = 0;
  ErrorMode errorMode_ = ErrorMode::Print;
  std::function<void()> abortHandler_;
  bool aborted_ = false;
  // Motion: the open MotionBegin's times and the requests of its samples.
  bool inMotion_ = false;
  std::vector<float> motionTimes_;
  std::vector<rib::Request> motionRequests_;
  rib::SourceLoc motionLoc_;
  // Transformation samples of the current transform (parallel to transforms_, empty when it
  // does not move), in the same (stored) form as transforms_.
  struct MovingTransform {
    std::vector<float> times;
    std::vector<Matrix> samples;
  };
  std::vector<MovingTransform> movingTransforms_;
  // Objects: definitions by handle, and the one being defined.
  std::map<std::string, ObjectDefinition> objects_;
  std::string definingObject_;
  ObjectDefinition defining_;
  size_t objectBlockDepth_ = 0;
  int objectSequence_ = 0;
  // Objects defined inside the current world block (removed at WorldEnd), those defined in a
  // frame outside its world (with the frame depth; removed at its FrameEnd), and those removed
  // (definition and the block they ended with), for a clear message when one is instanced.
  std::vector<std::string> worldObjects_;
  std::vector<std::pair<size_t, std::string>> frameObjects_;
  std::map<std::string, std::pair<rib::SourceLoc, std::string>> endedObjects_;
  // Procedural.cpp: running RunProgram processes, loaded DynamicLoad modules, declarations.
  struct ProceduralRuntime;
  std::shared_ptr<ProceduralRuntime> procedurals_;
  int proceduralDepth_ = 0;
  // Coordinate systems: those named before WorldBegin (restored at WorldEnd), and the
  // ScopedCoordinateSystem entries to undo when their block ends (Motion.cpp).
  std::map<std::string, Matrix> coordSysBeforeWorld_;
  struct ScopedCoordSys {
    size_t depth;
    std::string name;
    bool existed;
    Matrix previous;
  };
  std::vector<ScopedCoordSys> scopedCoordSys_;
};

}  // namespace tessera::state
