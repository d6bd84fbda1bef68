#include "runtime/render/Renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "compiler/shade/ShadingBindings.h"
#include "compiler/spirv/GlslToSpirv.h"
#include "runtime/geom/Dicer.h"
#include "runtime/geom/Split.h"
#include "runtime/output/Display.h"
#include "runtime/render/HostQueries.h"
#include "runtime/state/Camera.h"
#include "runtime/state/SearchPath.h"
#include "runtime/util/Parallel.h"
#include "runtime/vk/HostReserve.h"
#include "tessera/shading_abi.h"
#include "tessera/sl/Shader.h"

namespace tessera::render {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

uint32_t fbits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// Shading globals that primitive variables feed directly (not shader parameters).
bool isGlobalName(const std::string& n) {
  static const std::set<std::string> g = {"P", "Pw", "Pz", "N", "Cs", "Os", "s", "t", "st"};
  return g.count(n) > 0;
}

uint32_t wordsPerElement(sl::BaseType t) {
  switch (t) {
    case sl::BaseType::Point:
    case sl::BaseType::Vector:
    case sl::BaseType::Normal:
    case sl::BaseType::Color:
      return 3;
    case sl::BaseType::Matrix:
      return 16;
    default:
      return 1;
  }
}

// A growable array of words uploaded once per frame; never empty (Vulkan has no 0-byte buffers).
struct WordBuffer {
  std::vector<uint32_t> w;
  vk::Buffer upload(vk::Context& ctx, const char* name) {
    if (w.size() < 4) w.resize(4, 0);
    vk::Buffer b = ctx.createBuffer(w.size() * 4, name);
    ctx.upload(b, w.data(), w.size() * 4);
    return b;
  }
};

struct Group {
  const sl::CompiledShader* displacement = nullptr;
  const sl::CompiledShader* surface = nullptr;
  const sl::CompiledShader* atmosphere = nullptr;
  // The instances' values of the specialised parameters (sl::ParamInfo::specialised).
  std::optional<sl::InstanceValues> displacementValues, surfaceValues, atmosphereValues;
  std::shared_ptr<vk::Pipeline> pipeline;
  std::shared_ptr<vk::Pipeline> prologue;  // the uniform prologue's kernel, where it has one
  bool failed = false;
  sl::GroupQueries queries;  // attribute(), option() ... answered per primitive (HostQueries.h)
  // The light list every primitive of the group has (sl::GroupDesc::fixedLights); unset: the
  // kernel reads each grid's.
  std::optional<std::vector<sl::GroupDesc::FixedLight>> fixedLights;
};

// Light lists a combination of shaders may be specialised on (one kernel each); primitives
// with further lists share a kernel that reads the list per grid. Kept small: with light
// linking every list would be a kernel of its own, and lavapipe builds each one on every run
// (~35 ms for the bench's plastic group), so at most three kernels per set of shaders.
constexpr size_t kMaxFixedLightLists = 2;
// Longer lists are read per grid: the fixed path inlines each light of the list.
constexpr size_t kMaxFixedLights = 8;

struct PrimRecord {
  geom::Primitive prim;
  int group = -1;
  uint32_t primBase = 0, numRows = TSL_ROW_BUILTIN_COUNT;
  uint32_t surfaceParams = TSL_NONE, displacementParams = TSL_NONE, atmosphereParams = TSL_NONE;
  uint32_t lightList = TSL_NONE, objectMatrix = 0, flags = 0, id = 0;
  const state::Attributes* attributes = nullptr;  // for its host queries
  uint32_t queries = TSL_NONE;                    // TslGrid.queries
  uint32_t constants = TSL_NONE;                  // TslGrid.constants
};

struct GridRec {
  geom::GridDesc desc;
  int group;
};

// The frame's displays as the output module takes them (the default "ri.tif" where the RIB
// names none): Quantize, Exposure and the dither seed from the options.
std::vector<output::DisplaySpec> displaySpecs(const state::Options& opt, uint32_t frameNo) {
  std::vector<state::DisplaySpec> displays = opt.displays;
  if (displays.empty()) displays.push_back({"ri.tif", "file", "rgba", {}});
  std::vector<output::DisplaySpec> specs;
  for (const state::DisplaySpec& d : displays) {
    output::DisplaySpec ds;
    ds.name = d.name;
    ds.type = d.type;
    ds.mode = d.mode;
    const state::QuantizeSpec& q = opt.quantizeRgba;
    if (!(q.one == 255 && q.min == 0 && q.max == 255 && q.ditherAmplitude == 0.5f))
      ds.colorQuantize = output::Quantize{q.one, q.min, q.max, q.ditherAmplitude};
    const state::QuantizeSpec& z = opt.quantizeZ;
    if (z.one != 0) ds.depthQuantize = output::Quantize{z.one, z.min, z.max, z.ditherAmplitude};
    ds.exposure = {opt.exposureGain, opt.exposureGamma};
    ds.fullWidth = opt.xres;
    ds.fullHeight = opt.yres;
    ds.ditherSeed = frameNo;
    specs.push_back(std::move(ds));
  }
  return specs;
}

}  // namespace

// Per-frame tables: strings, matrices, parameter blocks, lights.
struct Renderer::Frame {
  std::unordered_map<std::string, uint32_t> ids;
  std::vector<std::string> strings;
  std::vector<std::array<float, 16>> matrices;
  WordBuffer params, lightLists, prims;
  std::vector<abi::TslLight> lights;
  std::map<std::vector<uint32_t>, uint32_t> lightListOffsets;
  std::map<const state::ShaderInstance*, uint32_t> shaderMatrix;

  uint32_t intern(const std::string& s) {
    auto it = ids.find(s);
    if (it != ids.end()) return it->second;
    uint32_t id = uint32_t(strings.size());
    strings.push_back(s);
    ids.emplace(s, id);
    return id;
  }
  uint32_t addMatrix(const state::Matrix& m) {
    matrices.push_back(m.toFloats());
    return uint32_t(matrices.size() - 1);
  }
  uint32_t matrixOfShader(const state::ShaderInstance* inst) {
    auto it = shaderMatrix.find(inst);
    if (it != shaderMatrix.end()) return it->second;
    return shaderMatrix[inst] = addMatrix(inst->shaderToCamera);
  }
  uint32_t lightListOf(const std::vector<uint32_t>& on) {
    auto it = lightListOffsets.find(on);
    if (it != lightListOffsets.end()) return it->second;
    uint32_t at = uint32_t(lightLists.w.size());
    lightLists.w.push_back(uint32_t(on.size()));
    lightLists.w.insert(lightLists.w.end(), on.begin(), on.end());
    lightListOffsets[on] = at;
    return at;
  }

  // The values instance `inst` on `prim` gives the specialised parameters of `cs` (string
  // operations fold on them: the group is linked per distinct set), with the same precedence
  // as paramBlock(): a constant primitive variable, then the instance's list, else the
  // default; and the parameters that parameter block `block` binds to point-block rows.
  std::optional<sl::InstanceValues> instanceValues(const sl::CompiledShader& cs,
                                                   const state::ShaderInstance* inst,
                                                   const geom::Primitive* prim, uint32_t block) {
    sl::InstanceValues v;
    for (size_t i = 0; i < cs.params.size(); ++i) {
      uint32_t h = params.w[block + 1 + i];
      if (h != TSL_NONE && h != sl::kParamDefault) v.rows.insert(cs.params[i].name);
    }
    for (const sl::ParamInfo& p : cs.params) {
      if (!p.specialised) continue;
      const geom::PrimVar* pv = prim && !isGlobalName(p.name) ? prim->primvar(p.name) : nullptr;
      if (pv && p.type == sl::BaseType::String && !pv->strings.empty()) {
        v.strings[p.name] = pv->strings;
        continue;
      }
      if (pv && p.type == sl::BaseType::Float && pv->strings.empty() &&
          uint32_t(pv->components) == uint32_t(std::max(1, p.arraySize))) {
        bool perPoint = pv->interp == geom::Interp::Varying || pv->interp == geom::Interp::Vertex ||
                        (pv->interp == geom::Interp::Uniform && prim->numFaces > 1);
        if (!perPoint) v.floats[p.name] = pv->values;  // else a row (v.rows)
        continue;
      }
      if (!inst) continue;
      for (const rib::Param& q : inst->params) {
        if (q.name != p.name) continue;
        if (p.type == sl::BaseType::String && !q.strings.empty()) v.strings[p.name] = q.strings;
        if (p.type == sl::BaseType::Float) {
          std::vector<float> f = q.floats;
          if (f.empty())
            for (int x : q.ints) f.push_back(float(x));
          if (!f.empty()) v.floats[p.name] = f;
        }
      }
    }
    return v;
  }

  // Writes the parameter block of `cs` for instance `inst` on primitive `prim` (may be null) and
  // returns its word offset. Primitive variables named like a parameter override the
  // instance's value; varying ones get a point-block row (allocated in *rows / *bindings).
  uint32_t paramBlock(const sl::CompiledShader& cs, const state::ShaderInstance* inst,
                      const geom::Primitive* prim, std::map<std::string, uint32_t>* rowOf,
                      std::vector<geom::RowBinding>* bindings, uint32_t* numRows) {
    uint32_t base = uint32_t(params.w.size());
    uint32_t words = std::max<uint32_t>(cs.paramBlockWords, 1 + uint32_t(cs.params.size()));
    for (const sl::ParamInfo& p : cs.params) words = std::max(words, p.valueOffset + p.words);
    params.w.resize(base + words, 0);
    params.w[base] = inst ? matrixOfShader(inst) : TSL_MATRIX_IDENTITY;
    for (size_t i = 0; i < cs.params.size(); ++i) {
      const sl::ParamInfo& p = cs.params[i];
      uint32_t& header = params.w[base + 1 + i];
      header = sl::kParamDefault;
      uint32_t per = wordsPerElement(p.type);
      uint32_t elems = std::max(1, p.arraySize);
      // Primitive variable first.
      const geom::PrimVar* pv = prim && !isGlobalName(p.name) ? prim->primvar(p.name) : nullptr;
      if (pv && !pv->strings.empty() && p.type == sl::BaseType::String) {
        for (uint32_t e = 0; e < elems && e < pv->strings.size(); ++e)
          params.w[base + p.valueOffset + e] = intern(pv->strings[e]);
        header = TSL_NONE;
        continue;
      }
      if (pv && pv->strings.empty() && uint32_t(pv->components) == per * elems) {
        bool perPoint = pv->interp == geom::Interp::Varying || pv->interp == geom::Interp::Vertex ||
                        (pv->interp == geom::Interp::Uniform && prim->numFaces > 1);
        if (perPoint) {
          auto it = rowOf->find(p.name);
          uint32_t row;
          if (it != rowOf->end()) {
            row = it->second;
          } else {
            row = *numRows;
            *numRows += per * elems;
            (*rowOf)[p.name] = row;
            bindings->push_back({pv, row, {}});
          }
          header = row;
          continue;
        }
        for (uint32_t k = 0; k < per * elems && k < pv->values.size(); ++k)
          params.w[base + p.valueOffset + k] = fbits(pv->values[k]);
        header = TSL_NONE;
        continue;
      }
      // Then the shader instance's parameter list.
      const rib::Param* given = nullptr;
      if (inst)
        for (const rib::Param& q : inst->params)
          if (q.name == p.name) given = &q;
      if (!given) continue;  // the generated code computes the default
      if (p.type == sl::BaseType::String) {
        if (given->strings.empty()) continue;
        for (uint32_t e = 0; e < elems && e < given->strings.size(); ++e)
          params.w[base + p.valueOffset + e] = intern(given->strings[e]);
        header = TSL_NONE;
        continue;
      }
      std::vector<float> v = given->floats;
      if (v.empty())
        for (int x : given->ints) v.push_back(float(x));
      if (v.empty()) continue;
      // Points, vectors and normals given to a shader are in its "shader" space.
      using G = state::Matrix::Geometric;
      std::optional<G> g = p.type == sl::BaseType::Point    ? std::optional(G::Point)
                           : p.type == sl::BaseType::Vector ? std::optional(G::Vector)
                           : p.type == sl::BaseType::Normal ? std::optional(G::Normal)
                                                            : std::nullopt;
      if (g)
        inst->shaderToCamera.transformTriples(*g, v.data(), std::min<size_t>(elems, v.size() / 3));
      if (per == 3 && v.size() == 1 && p.arraySize == 0)  // a single float for a colour
        v = {v[0], v[0], v[0]};
      for (uint32_t k = 0; k < per * elems && k < v.size(); ++k)
        params.w[base + p.valueOffset + k] = fbits(v[k]);
      header = TSL_NONE;
    }
    return base;
  }
};

namespace {
std::shared_future<vk::Context*> readyContext(vk::Context& ctx) {
  std::promise<vk::Context*> p;
  p.set_value(&ctx);
  return p.get_future().share();
}
}  // namespace

Renderer::Renderer(vk::Context& ctx, RenderOptions options, state::DiagnosticSink diagnostics)
    : Renderer(readyContext(ctx), std::move(options), std::move(diagnostics)) {}

Renderer::Renderer(std::shared_future<vk::Context*> context, RenderOptions options,
                   state::DiagnosticSink diagnostics)
    : context_(std::move(context)),
      options_(std::move(options)),
      diagnostics_(std::move(diagnostics)),
      library_([&] {
        std::vector<std::string> dirs = options_.shaderDirs;
        std::vector<std::string> std = options_.standardShaderDirs.empty()
                                           ? defaultStandardShaderDirs()
                                           : options_.standardShaderDirs;
        dirs.insert(dirs.end(), std.begin(), std.end());
        return dirs;
      }()) {}

Renderer::~Renderer() = default;

void Renderer::report(rib::Severity s, const rib::SourceLoc& loc, const std::string& msg) {
  if (s == rib::Severity::Error || s == rib::Severity::Severe) ++errors_;
  if (diagnostics_) diagnostics_(rib::Diagnostic{s, loc, msg});
}

size_t Renderer::flushPrintf(const vk::Buffer& messages, size_t capacityWords,
                             const std::vector<std::string>& strings) {
  uint32_t used = 0;
  ctx().download(messages, &used, sizeof used);
  if (used == 0) return 0;
  size_t n = std::min<size_t>(size_t(used) + 2, capacityWords);
  std::vector<uint32_t> words(n);
  ctx().download(messages, words.data(), n * sizeof(uint32_t));
  size_t lost = 0;
  std::string text = sl::formatPrintfMessages(
      words.data(), n,
      [&](uint32_t id) { return id < strings.size() ? strings[id] : std::string(); }, &lost);
  if (options_.printfOutput) {
    options_.printfOutput(text);
  } else {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  }
  const uint32_t zero = 0;
  ctx().upload(messages, &zero, sizeof zero);  // the next batch starts an empty buffer
  return lost;
}

void Renderer::renderWorld(const state::World& world) {
  auto tFrame = Clock::now();
  FrameStats st;
  const state::Options& opt = world.options;
  state::Camera cam = state::Camera::fromOptions(opt);
  hider::HiderOptions ho;
  ho.xres = opt.xres;
  ho.yres = opt.yres;
  ho.cropX0 = cam.cropX0;
  ho.cropX1 = cam.cropX1;
  ho.cropY0 = cam.cropY0;
  ho.cropY1 = cam.cropY1;
  ho.xsamples = std::max(1, int(std::lround(opt.xsamples)));
  ho.ysamples = std::max(1, int(std::lround(opt.ysamples)));
  ho.filter = opt.filter;
  ho.xwidth = opt.filterWidth[0];
  ho.ywidth = opt.filterWidth[1];
  ho.seed = uint32_t(world.frameNumber);
  ho.camera.cameraToRaster = cam.rasterMatrixColumnForm();
  ho.camera.orthographic = cam.orthographic;
  ho.camera.nearClip = float(cam.nearClip);
  ho.camera.farClip = float(std::min(cam.farClip, 1e30));
  // Depth is filtered only for a display that stores it, or for a caller that keeps the image
  // in memory (lastImage()).
  ho.depth = !options_.writeDisplays ||
             std::any_of(opt.displays.begin(), opt.displays.end(), [](const state::DisplaySpec& d) {
               return output::displayStoresDepth(d.type, d.mode);
             });
  // One 8-bit RGBA display: the filter quantizes (no float image, no host pass over it).
  if (options_.writeDisplays && options_.quantizeOnDevice && !ho.depth) {
    const std::vector<output::DisplaySpec> specs = displaySpecs(opt, uint32_t(world.frameNumber));
    if (specs.size() == 1)
      if (std::optional<output::Quantize> q = output::bytesQuantize(specs[0]))
        ho.quantizeBytes = hider::HiderOptions::ByteQuantize{q->one, q->min, q->max, q->dither,
                                                             specs[0].ditherSeed};
  }
  // The hider's kernels are built on other threads as soon as the context exists, while this
  // one prepares, splits and links the shading groups (and the dice kernels, which depend on
  // the groups' globals, once they are linked): pipeline creation is most of a small frame's
  // time on lavapipe (spirv -> NIR -> LLVM). Nothing before the link needs the context.
  // (Host threads: see runtime/util/Parallel.h for why not std::async.)
  HostFuture<std::unique_ptr<hider::Hider>> hiderReady =
      hostAsync([context = context_, ho] { return hider::Hider::create(*context.get(), ho); });
  std::optional<geom::DiceKernels> dicer;
  HostFuture<void> dicerReady;
  std::vector<std::string> dirs = library_.searchDirs(opt.shaderPath, world.sourceFile);
  Frame fr;
  fr.intern("");
  // Fixed matrices (row-vector row-major = the GLSL column-major matrix on column vectors).
  state::Matrix camToWorld = opt.worldToCamera.inverse();
  fr.addMatrix(state::Matrix::identity());  // TSL_MATRIX_IDENTITY
  fr.addMatrix(camToWorld);                 // CURRENT_TO_WORLD
  fr.addMatrix(opt.worldToCamera);          // WORLD_TO_CURRENT
  fr.addMatrix(cam.cameraToScreen);         // CURRENT_TO_SCREEN
  fr.addMatrix(cam.cameraToNdc);            // CURRENT_TO_NDC
  fr.addMatrix(cam.cameraToRaster);         // CURRENT_TO_RASTER
  std::map<std::string, uint32_t> namedSpace = {
      {"current", TSL_MATRIX_IDENTITY},       {"camera", TSL_MATRIX_IDENTITY},
      {"world", TSL_MATRIX_CURRENT_TO_WORLD}, {"screen", TSL_MATRIX_CURRENT_TO_SCREEN},
      {"NDC", TSL_MATRIX_CURRENT_TO_NDC},     {"raster", TSL_MATRIX_CURRENT_TO_RASTER}};
  for (const auto& [name, toCamera] : world.coordinateSystems)
    if (!namedSpace.count(name)) namedSpace[name] = fr.addMatrix(toCamera.inverse());

  // ---- Lights ----
  auto t0 = Clock::now();
  std::vector<const sl::CompiledShader*> lightTypes;
  // One light type per shader and distinct values of its specialised parameters.
  std::vector<std::optional<sl::InstanceValues>> lightTypeValues;
  std::vector<int> lightSlot(world.lights.size(), -1);  // world light -> lights[] index
  std::map<const state::ShaderInstance*, const sl::CompiledShader*> resolved;
  std::set<const state::ShaderInstance*> reported;
  auto resolve = [&](const std::shared_ptr<const state::ShaderInstance>& inst,
                     sl::ShaderKind want) -> const sl::CompiledShader* {
    if (!inst) return nullptr;
    auto it = resolved.find(inst.get());
    if (it != resolved.end()) return it->second;
    std::string msg;
    const sl::CompiledShader* s = library_.find(inst->name, dirs, &msg);
    if (s && s->kind != want) {
      msg = "shader \"" + inst->name + "\" is a " + sl::toString(s->kind) + " shader, not a " +
            sl::toString(want) + " shader";
      s = nullptr;
    }
    if (!s && reported.insert(inst.get()).second)
      report(rib::Severity::Warning, inst->loc,
             msg + (want == sl::ShaderKind::Surface ? " (default surface used)" : " (ignored)"));
    resolved[inst.get()] = s;
    return s;
  };
  for (size_t i = 0; i < world.lights.size(); ++i) {
    const state::Light& l = world.lights[i];
    const sl::CompiledShader* s = resolve(l.shader, sl::ShaderKind::Light);
    if (!s) continue;
    std::map<std::string, uint32_t> noRows;
    std::vector<geom::RowBinding> noBindings;
    uint32_t rows = 0;
    uint32_t block = fr.paramBlock(*s, l.shader.get(), nullptr, &noRows, &noBindings, &rows);
    std::optional<sl::InstanceValues> values =
        fr.instanceValues(*s, l.shader.get(), nullptr, block);
    uint32_t type = 0;
    while (type < lightTypes.size() && !(lightTypes[type] == s && lightTypeValues[type] == values))
      ++type;
    if (type == lightTypes.size()) {
      lightTypes.push_back(s);
      lightTypeValues.push_back(values);
    }
    // __category: the names illuminance(category, ...) matches, as interned ids.
    uint32_t categories = TSL_NONE;
    for (const rib::Param& q : l.shader->params)
      if (q.name == "__category" && !q.strings.empty()) {
        std::vector<uint32_t> ids;
        std::string cur;
        for (char c : q.strings[0] + ",") {
          if (c == ',') {
            if (!cur.empty()) ids.push_back(fr.intern(cur));
            cur.clear();
          } else if (c != ' ') {
            cur += c;
          }
        }
        categories = uint32_t(fr.lightLists.w.size());
        fr.lightLists.w.push_back(uint32_t(ids.size()));
        fr.lightLists.w.insert(fr.lightLists.w.end(), ids.begin(), ids.end());
      }
    lightSlot[i] = int(fr.lights.size());
    fr.lights.push_back({type, block, TSL_LIGHT_ON, categories});
  }

  // ---- Primitives and their shading groups ----
  const sl::CompiledShader* defaultSurface = library_.defaultSurface(dirs);
  if (!defaultSurface) throw vk::Error("the default surface shader could not be built");
  std::vector<Group> groups;
  std::map<std::tuple<const void*, const void*, const void*, std::string>, int> groupOf;
  std::map<std::tuple<const void*, const void*, const void*, std::string>,
           std::set<std::vector<uint32_t>>>
      fixedListsOf;
  std::vector<PrimRecord> prims;
  for (const state::GeometryItem& item : world.geometry) {
    std::vector<geom::Primitive> built;
    std::string err;
    if (!geom::buildPrimitives(item, &built, &err)) {
      // Requests the state accepts but that do not render yet are a warning (once each).
      static const std::set<std::string> later = {"PatchMesh", "GeneralPolygon",
                                                  "PointsGeneralPolygons"};
      if (later.count(item.request.name)) {
        if (unsupportedWarned_.insert(item.request.name).second)
          report(rib::Severity::Warning, item.request.loc,
                 item.request.name + " does not render yet (skipped)");
      } else {
        report(rib::Severity::Error, item.request.loc, err);
      }
      continue;
    }
    const state::Attributes& a = *item.attributes;
    const sl::CompiledShader* surf = resolve(a.surface, sl::ShaderKind::Surface);
    if (!surf) surf = defaultSurface;
    const sl::CompiledShader* disp = resolve(a.displacement, sl::ShaderKind::Displacement);
    const sl::CompiledShader* atm = resolve(a.atmosphere, sl::ShaderKind::Volume);
    std::vector<uint32_t> on;
    for (size_t i = 0; i < a.lightsOn.size() && i < lightSlot.size(); ++i)
      if (a.lightsOn[i] && lightSlot[i] >= 0) on.push_back(uint32_t(lightSlot[i]));
    for (geom::Primitive& p : built) {
      PrimRecord r;
      r.attributes = &a;
      r.id = uint32_t(prims.size());
      r.objectMatrix = fr.addMatrix(item.objectToCamera);
      r.lightList = fr.lightListOf(on);
      r.flags = (p.flipNormals ? TSL_GRID_FLIP_NORMALS : 0u) |
                (a.sides == 2 ? TSL_GRID_TWO_SIDED : 0u) | (p.hasN ? TSL_GRID_HAS_N : 0u) |
                (a.smoothShading ? 0u : TSL_GRID_CONSTANT_SHADING);
      std::map<std::string, uint32_t> rowOf;
      // Cs and Os without a primitive variable are the attribute's, the same at every point:
      // they go with the grid record (params), not as rows the dicer would fill.
      std::vector<geom::RowBinding> bindings = geom::builtinRows(p, false);
      {
        bool rowCs = false, rowOs = false;
        for (const geom::RowBinding& b : bindings) {
          rowCs = rowCs || b.row == TSL_ROW_CS;
          rowOs = rowOs || b.row == TSL_ROW_OS;
        }
        if (!rowCs || !rowOs) {
          r.constants = uint32_t(fr.params.w.size());
          for (float c : a.color) fr.params.w.push_back(fbits(c));
          for (float o : a.opacity) fr.params.w.push_back(fbits(o));
          r.flags |= (rowCs ? 0u : TSL_GRID_CS_CONSTANT) | (rowOs ? 0u : TSL_GRID_OS_CONSTANT);
        }
      }
      uint32_t rows = TSL_ROW_BUILTIN_COUNT;
      r.surfaceParams =
          fr.paramBlock(*surf, a.surface ? a.surface.get() : nullptr, &p, &rowOf, &bindings, &rows);
      if (disp)
        r.displacementParams =
            fr.paramBlock(*disp, a.displacement.get(), &p, &rowOf, &bindings, &rows);
      if (atm)
        r.atmosphereParams = fr.paramBlock(*atm, a.atmosphere.get(), &p, &rowOf, &bindings, &rows);
      {
        // The group: the shaders, their instances' specialised values on this primitive and
        // which parameters are bound to rows (the rest decode grid-uniform).
        Group g;
        g.displacement = disp;
        g.surface = surf;
        g.atmosphere = atm;
        g.surfaceValues = fr.instanceValues(*surf, a.surface.get(), &p, r.surfaceParams);
        if (disp)
          g.displacementValues =
              fr.instanceValues(*disp, a.displacement.get(), &p, r.displacementParams);
        if (atm)
          g.atmosphereValues = fr.instanceValues(*atm, a.atmosphere.get(), &p, r.atmosphereParams);
        auto keyOf = [](const std::optional<sl::InstanceValues>& v) {
          return v ? "{" + v->key() + "}" : std::string("-");
        };
        auto key = std::make_tuple(
            (const void*)disp, (const void*)surf, (const void*)atm,
            keyOf(g.displacementValues) + keyOf(g.surfaceValues) + keyOf(g.atmosphereValues));
        // Specialised on the primitive's light list, for the first few lists of these shaders.
        std::set<std::vector<uint32_t>>& lists = fixedListsOf[key];
        static const bool fixedListsOff = [] {
          const char* e = std::getenv("TESSERA_SL_FIXED_LIGHTS");  // "0": A/B, lists per grid
          return e && std::string(e) == "0";
        }();
        if (!fixedListsOff && on.size() <= kMaxFixedLights &&
            (lists.count(on) || lists.size() < kMaxFixedLightLists)) {
          lists.insert(on);
          g.fixedLights.emplace();
          for (uint32_t l : on) g.fixedLights->push_back({l, fr.lights[l].shaderType});
          std::string listKey = "|lights";
          for (uint32_t l : on) listKey += " " + std::to_string(l);
          std::get<3>(key) += listKey;
        }
        auto [git, inserted] = groupOf.emplace(key, int(groups.size()));
        if (inserted) groups.push_back(std::move(g));
        r.group = git->second;
      }
      r.numRows = rows;
      r.primBase = geom::packPrimitive(p, bindings, &fr.prims.w);
      // Opaque before shading: the shaders leave Oi = Os, and Os is 1 (closed-surface culling).
      p.opaque = surf->opacityIsOs && (!atm || atm->opacityIsOs) && !p.primvar("Os") &&
                 a.opacity == std::array<float, 3>{1, 1, 1};
      if (p.opaque) r.flags |= TSL_GRID_OPAQUE;
      r.prim = std::move(p);
      prims.push_back(std::move(r));
    }
  }
  st.primitives = prims.size();
  st.hostMs["prepare"] += msSince(t0);

  std::array<bool, geom::kNumFamilies> families{};
  uint32_t quadrics = 0;  // the quadric types present (the quadrics' dice kernel is built for them)
  for (const PrimRecord& r : prims) {
    families[size_t(r.prim.family)] = true;
    if (r.prim.family == geom::Family::Quadric) quadrics |= 1u << uint32_t(r.prim.quadric);
  }
  // ---- Split ----
  t0 = Clock::now();
  std::vector<GridRec> grids;
  {
    geom::SplitOptions so;
    so.maxGridPoints = TSL_MAX_GRID_POINTS;
    so.cullMargin = std::max(opt.filterWidth[0], opt.filterWidth[1]) * 0.5 + 1;
    // Primitives split independently: contiguous ranges on the machine's cores (400 spheres:
    // about 100 ms on one core, longer than the context creation it overlaps), merged in
    // primitive order, so the grids are the same as a serial split's.
    const size_t n = prims.size(), parts = hostWorkers(n / 16);
    std::vector<std::vector<GridRec>> partGrids(parts);
    std::vector<geom::SplitStats> partStats(parts);
    forEachPart(parts, [&](size_t part) {
      std::vector<geom::GridDesc> out;
      for (size_t i = n * part / parts; i < n * (part + 1) / parts; ++i) {
        out.clear();
        geom::splitPrimitive(prims[i].prim, uint32_t(i), cam, so, &out, &partStats[part]);
        for (const geom::GridDesc& d : out) partGrids[part].push_back({d, prims[i].group});
      }
    });
    for (size_t part = 0; part < parts; ++part) {
      grids.insert(grids.end(), partGrids[part].begin(), partGrids[part].end());
      st.culled += partStats[part].culled;
      st.eyeSplitDiscarded += partStats[part].eyeSplitDiscarded;
    }
  }
  std::stable_sort(grids.begin(), grids.end(),
                   [](const GridRec& a, const GridRec& b) { return a.group < b.group; });
  st.hostMs["split"] += msSince(t0);

  // The wait for the Vulkan device below (on a machine without a GPU, lavapipe loading LLVM:
  // 20-30 ms after the split) touches the host memory the first batch's points will live in
  // (vk::HostReserve): lavapipe imports it for the batch's block, whose first touch otherwise
  // made the first batch's dice pass 30-45 ms instead of 6-8.
  // A grid's block of point rows in a batch (the batch loop below fills batches by it).
  auto pointFloats = [&](const GridRec& g) {
    return size_t(prims[g.desc.primitive].numRows) * TSL_MAX_GRID_POINTS;
  };
  if (frames_ == 0 && vk::Context::cpuOnlyMachine() &&
      context_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    // The first batch as the loop will fill it (grids of groups that fail to link, known only
    // later, count here; a batch's block that comes out larger than the reserve is allocated
    // as before, and the reserve unmapped).
    size_t firstBatch = 0;
    for (size_t i = 0; i < grids.size() && i < options_.maxBatchGrids; ++i) {
      const size_t need = pointFloats(grids[i]) * 4;
      if (i > 0 && firstBatch + need > options_.maxBatchPointBytes) break;
      firstBatch += need;
    }
    if (firstBatch > vk::Context::kOwnBlockRequestBytes)
      vk::HostReserve::global().touch(firstBatch, [&] {
        return context_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
      });
  }

  // ---- Link the groups that have grids ----
  t0 = Clock::now();
  std::vector<bool> used(groups.size(), false);
  for (const GridRec& g : grids) used[size_t(g.group)] = true;
  auto internFn = [&](const std::string& s) { return fr.intern(s); };
  struct LinkedGroup {
    std::vector<uint32_t> shading, prologue;
  };
  std::vector<LinkedGroup> linked(groups.size());
  uint32_t globalsRead = 0;  // TSL_GLOBAL_* bits of the groups' kernels
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    if (!used[gi]) continue;
    Group& g = groups[gi];
    sl::GroupDesc desc;
    desc.displacement = g.displacement;
    desc.surface = g.surface;
    desc.atmosphere = g.atmosphere;
    desc.lights = lightTypes;
    desc.displacementValues = g.displacementValues;
    desc.surfaceValues = g.surfaceValues;
    desc.atmosphereValues = g.atmosphereValues;
    desc.lightValues = lightTypeValues;
    desc.fixedLights = g.fixedLights;
    desc.writeNormals = false;  // nothing reads N after shading (project.comp: P, Ci, Oi)
    std::string error;
    if (const char* dump = std::getenv("TESSERA_DUMP_GROUPS")) {
      // Debugging aid: the linked GLSL of each shading group.
      // Groups of one surface specialised differently: the later ones get their index.
      std::string path = std::string(dump) + "/group_" + g.surface->name +
                         (gi ? "_" + std::to_string(gi) : std::string()) + ".glsl";
      if (FILE* f = std::fopen(path.c_str(), "w")) {
        std::string src = sl::linkGroup(desc, internFn);
        std::fwrite(src.data(), 1, src.size(), f);
        std::fclose(f);
      }
    }
    linked[gi].shading =
        sl::linkGroupSpirv(desc, internFn, &error, &g.queries, &linked[gi].prologue);
    if (linked[gi].shading.empty()) {
      g.failed = true;
      report(rib::Severity::Error, {world.sourceFile, 0},
             "shading group (surface \"" + g.surface->name + "\") failed to build: " + error);
      continue;
    }
    globalsRead |= g.queries.globalsRead;
  }
  // The dice kernels write the rows of the globals some group reads (built on another thread
  // as soon as the context exists, meanwhile the shading groups' pipelines on this one).
  dicerReady = hostAsync([&dicer, families, globalsRead, quadrics, context = context_] {
    dicer.emplace(*context.get(), globalsRead, quadrics);
    for (int f = 0; f < geom::kNumFamilies; ++f)
      if (families[size_t(f)]) dicer->pipeline(geom::Family(f));
  });
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    Group& g = groups[gi];
    if (!used[gi] || g.failed) continue;
    std::vector<uint32_t> spirv = std::move(linked[gi].shading);
    std::vector<uint32_t> prologueSpirv = std::move(linked[gi].prologue);
    // Pipelines are memoised by SPIR-V in the context; the prologue's kernel is built on
    // another core meanwhile.
    vk::Context& context = ctx();  // (waits for it the first time)
    auto build = [&context](std::vector<uint32_t> code, std::string name) {
      return context.pipeline(sl::shadingGroupPipeline(std::move(name), std::move(code)));
    };
    HostFuture<std::shared_ptr<vk::Pipeline>> prologue;
    if (!prologueSpirv.empty())
      prologue = hostAsync([&build, code = std::move(prologueSpirv),
                            name = "shade " + g.surface->name + " (uniform prologue)"]() mutable {
        return build(std::move(code), std::move(name));
      });
    g.pipeline = build(std::move(spirv), "shade " + g.surface->name);
    if (prologue.valid()) g.prologue = prologue.get();
  }
  st.groups = std::count(used.begin(), used.end(), true);
  st.hostMs["link"] += msSince(t0);

  // ---- Host queries: the answers of attribute(), option() ... per primitive ----
  {
    std::string ribDir = world.sourceFile.substr(0, world.sourceFile.find_last_of('/') + 1);
    auto c2w = camToWorld.toFloats();
    TextureInfoCache textures(
        [&](const std::string& n) {
          return state::findOnSearchPath(n, opt.searchPath("texture"), {}, ribDir);
        },
        std::vector<float>(c2w.begin(), c2w.end()));
    FrameQueries queries(opt, &textures, internFn);
    for (PrimRecord& p : prims) {
      const Group& g = groups[size_t(p.group)];
      p.queries = queries.block(
          g.queries, *p.attributes,
          [&](sl::ShaderKind k, int i) -> std::optional<std::string> {
            bool surf = k == sl::ShaderKind::Surface, disp = k == sl::ShaderKind::Displacement;
            const sl::CompiledShader* s = surf ? g.surface : disp ? g.displacement : g.atmosphere;
            uint32_t b = surf ? p.surfaceParams : disp ? p.displacementParams : p.atmosphereParams;
            if (!s) return std::nullopt;
            return paramBlockString(*s, fr.params.w, b, i,
                                    [&](uint32_t id) { return fr.strings.at(id); });
          },
          &fr.params.w);
    }
    for (const std::string& w : textures.takeWarnings())
      if (textureWarned_.insert(w).second)  // once per renderer, not once per frame
        report(rib::Severity::Warning, {world.sourceFile, 0}, w);
  }

  // ---- Frame buffers ----
  t0 = Clock::now();
  std::vector<uint32_t> spaceOfString(fr.strings.size(), TSL_NONE);
  for (size_t i = 0; i < fr.strings.size(); ++i)
    if (auto it = namedSpace.find(fr.strings[i]); it != namedSpace.end())
      spaceOfString[i] = it->second;
  WordBuffer spaceW{spaceOfString}, matW, lightW;
  for (const auto& m : fr.matrices)
    for (float f : m) matW.w.push_back(fbits(f));
  for (const abi::TslLight& l : fr.lights) {
    lightW.w.insert(lightW.w.end(), {l.shaderType, l.params, l.flags, l.categories});
  }
  // printf records (shading_abi.h): word 0 words used, word 1 capacity. Only those two are
  // uploaded: the records are read back up to the words used, and the rest of the buffer
  // stays untouched memory in frames that print nothing (1 MiB of host and of device memory).
  const uint32_t msgCapacity = std::max<uint32_t>(options_.printfWords, 4u);
  const uint32_t msgHeader[2] = {0u, msgCapacity};
  size_t printfLost = 0;
  vk::Buffer paramsBuf = fr.params.upload(ctx(), "params");
  vk::Buffer lightsBuf = lightW.upload(ctx(), "lights");
  vk::Buffer listsBuf = fr.lightLists.upload(ctx(), "lightLists");
  vk::Buffer matBuf = matW.upload(ctx(), "matrices");
  vk::Buffer spaceBuf = spaceW.upload(ctx(), "spaceOfString");
  vk::Buffer msgBuf = ctx().createBuffer(size_t(msgCapacity) * 4, "messages");
  ctx().upload(msgBuf, msgHeader, sizeof msgHeader);
  vk::Buffer primBuf = fr.prims.upload(ctx(), "prims");

  // Built on another thread since the frame began (see hiderReady).
  std::unique_ptr<hider::Hider> hider = hiderReady.get();
  hider->expectGrids(grids.size());
  dicerReady.get();
  st.hostMs["setup"] += msSince(t0);

  // ---- Batches: dice -> shade -> hide ----
  size_t maxPointBytes = std::min(options_.maxBatchPointBytes, ctx().maxStorageBufferRange());
  uint32_t maxGrids = std::min<uint32_t>(options_.maxBatchGrids, ctx().maxWorkGroupCount(0));
  vk::Buffer pointsBuf, gridBuf, diceBuf, uniformsBuf;
  const uint32_t numLights = uint32_t(fr.lights.size());
  std::vector<abi::TslGrid> batchGrids;
  std::vector<uint32_t> diceWords[geom::kNumFamilies];
  std::vector<std::pair<int, uint32_t>> groupRuns;  // (group, count) in batch order
  size_t nextGrid = 0;
  uint32_t frameNo = uint32_t(world.frameNumber);
  while (nextGrid < grids.size()) {
    auto tb = Clock::now();
    batchGrids.clear();
    groupRuns.clear();
    for (auto& d : diceWords) d.clear();
    size_t floats = 0;
    while (nextGrid < grids.size() && batchGrids.size() < maxGrids) {
      const GridRec& g = grids[nextGrid];
      const PrimRecord& p = prims[g.desc.primitive];
      if (groups[size_t(g.group)].failed) {
        ++nextGrid;
        continue;
      }
      size_t need = pointFloats(g);
      if (!batchGrids.empty() && (floats + need) * 4 > maxPointBytes) break;
      abi::TslGrid t{};
      t.nu = g.desc.nu;
      t.nv = g.desc.nv;
      t.dataBase = uint32_t(floats);
      t.numRows = p.numRows;
      t.surfaceParams = p.surfaceParams;
      t.displacementParams = p.displacementParams;
      t.atmosphereParams = p.atmosphereParams;
      t.lightList = p.lightList;
      t.objectToCurrent = p.objectMatrix;
      t.flags = p.flags;
      // The hidden back of a closed surface (Split.h GridDesc::outward).
      if (g.desc.outward != 0)
        t.flags |= TSL_GRID_HIDDEN_BACK | (g.desc.outward < 0 ? TSL_GRID_OUTWARD_FLIP : 0u);
      t.primitive = p.id;
      t.queries = p.queries;
      t.constants = p.constants;
      t.serial = uint32_t(nextGrid);
      batchGrids.push_back(t);
      auto dg = geom::packDiceGrid(g.desc, t.dataBase, p.primBase, p.prim.flipNormals);
      auto& dw = diceWords[int(p.prim.family)];
      dw.insert(dw.end(), dg.begin(), dg.end());
      if (groupRuns.empty() || groupRuns.back().first != g.group) groupRuns.push_back({g.group, 0});
      ++groupRuns.back().second;
      floats += need;
      st.shadedPoints += uint64_t(t.nu) * t.nv;
      ++nextGrid;
    }
    if (batchGrids.empty()) break;
    // Upload (buffers grow as needed and are reused across batches: each batch is submitted
    // and finished before the next is recorded).
    size_t pointBytes = floats * 4;
    if (pointsBuf.size() < pointBytes) pointsBuf = ctx().createBuffer(pointBytes, "points");
    size_t gridBytes = batchGrids.size() * sizeof(abi::TslGrid);
    if (gridBuf.size() < gridBytes) gridBuf = ctx().createBuffer(gridBytes, "grids");
    ctx().upload(gridBuf, batchGrids.data(), gridBytes);
    std::vector<uint32_t> allDice;
    uint32_t famFirst[geom::kNumFamilies], famCount[geom::kNumFamilies];
    for (int f = 0; f < geom::kNumFamilies; ++f) {
      famFirst[f] = uint32_t(allDice.size() / geom::kDiceGridWords);
      famCount[f] = uint32_t(diceWords[f].size() / geom::kDiceGridWords);
      allDice.insert(allDice.end(), diceWords[f].begin(), diceWords[f].end());
    }
    if (diceBuf.size() < allDice.size() * 4)
      diceBuf = ctx().createBuffer(allDice.size() * 4, "dice");
    ctx().upload(diceBuf, allDice.data(), allDice.size() * 4);
    st.hostMs["batch"] += msSince(tb);

    std::unique_ptr<vk::CommandList> cl = ctx().begin();
    cl->beginPass("dice");
    for (int f = 0; f < geom::kNumFamilies; ++f)
      dicer->record(*cl, geom::Family(f), diceBuf, famFirst[f], famCount[f], pointsBuf, primBuf);
    cl->endPass();
    cl->barrier();
    // Each run of grids of one group gets its region of the uniform prologue's values.
    std::vector<abi::TslShadePush> pushes;
    uint64_t uniformWords = 0;
    {
      uint32_t first = 0;
      for (const auto& [gi, count] : groupRuns) {
        abi::TslShadePush push{};
        push.firstGrid = first;
        push.numGrids = count;
        push.frame = frameNo;
        push.uniformBase = uint32_t(uniformWords);
        push.numLights = numLights;
        uniformWords += groups[size_t(gi)].queries.uniforms.regionWords(count, numLights);
        pushes.push_back(push);
        first += count;
      }
    }
    if (uniformWords * 4 > ctx().maxStorageBufferRange())
      throw vk::Error("the uniform prologue of a batch needs " + std::to_string(uniformWords * 4) +
                      " bytes, more than the device's " +
                      std::to_string(ctx().maxStorageBufferRange()) + "-byte buffer limit");
    size_t uniformBytes = std::max<size_t>(size_t(uniformWords) * 4, 16);
    if (uniformsBuf.size() < uniformBytes)
      uniformsBuf = ctx().createBuffer(uniformBytes, "uniforms");
    const vk::BufferRange bufs[TSL_SHADE_BINDINGS] = {gridBuf,     pointsBuf, paramsBuf, lightsBuf,
                                                      listsBuf,    matBuf,    spaceBuf,  msgBuf,
                                                      uniformsBuf, paramsBuf};
    if (uniformWords > 0) {
      // Uniform expressions once per grid and per light instance (shading_abi.h).
      cl->beginPass("shade.uniforms");
      for (size_t r = 0; r < groupRuns.size(); ++r) {
        const Group& g = groups[size_t(groupRuns[r].first)];
        if (!g.queries.uniforms.any()) continue;
        abi::TslShadePush push = pushes[r];
        push.prologue = 1;
        cl->dispatch(
            g.prologue ? *g.prologue : *g.pipeline, bufs, &push, sizeof(push),
            (push.numGrids + push.numLights + TSL_MAX_GRID_POINTS - 1) / TSL_MAX_GRID_POINTS);
      }
      cl->endPass();
      cl->barrier();
    }
    cl->beginPass("shade");
    for (size_t r = 0; r < groupRuns.size(); ++r)
      cl->dispatch(*groups[size_t(groupRuns[r].first)].pipeline, bufs, &pushes[r],
                   sizeof(pushes[r]), pushes[r].numGrids);
    cl->endPass();
    cl->barrier();
    // (The hider times its own passes: an enclosing one counted hide.project twice in the
    // --stats total.)
    hider::ShadedBatch batch;
    batch.grids = &gridBuf;
    batch.firstGrid = 0;
    batch.numGrids = uint32_t(batchGrids.size());
    batch.points = &pointsBuf;
    hider->hide(*cl, batch);
    auto ts = Clock::now();
    ctx().submit(*cl);
    st.hostMs["gpu wait"] += msSince(ts);
    for (const vk::PassTime& p : ctx().takePassTimes()) st.gpuMs[p.name] += p.ms;
    printfLost += flushPrintf(msgBuf, msgCapacity, fr.strings);
    st.grids += batchGrids.size();
    ++st.batches;
    if (options_.progress)
      std::fprintf(stderr, "\r%3d%%", int(100.0 * double(nextGrid) / double(grids.size())));
  }

  // ---- Resolve and displays ----
  t0 = Clock::now();
  if (printfLost > 0)
    report(rib::Severity::Warning, {world.sourceFile, 0},
           "printf() output of this frame's shaders did not fit its buffer: " +
               std::to_string(printfLost) + " words were lost");
  // The batch buffers are spent (each batch finished before the next): their memory goes back
  // to the allocator for the hider's sample buffers, instead of the hider touching fresh pages.
  pointsBuf = {};
  gridBuf = {};
  diceBuf = {};
  uniformsBuf = {};
  vk::HostReserve::global().discard();  // (untaken: not a CPU device, or a smaller batch)
  lastImage_ = hider->resolve();
  for (const vk::PassTime& p : ctx().takePassTimes()) st.gpuMs[p.name] += p.ms;
  hider::HiderStats hs = hider->stats();
  st.micropolygons = hs.micropolygons;
  st.samples = hs.samples;
  st.hostMs["resolve"] += msSince(t0);
  if (options_.progress) std::fprintf(stderr, "\r100%%\n");

  t0 = Clock::now();
  if (options_.writeDisplays) {
    // Display modules on Option "searchpath" "display" come before the built-in writers (the
    // CLI sets this earlier too, for its preload; programs using the Renderer get it here).
    output::setDisplaySearchPath(state::searchDirectories(opt.searchPath("display"), {}));
    for (const output::DisplaySpec& ds : displaySpecs(opt, frameNo)) {
      try {
        output::DisplayResult r = output::writeDisplay(lastImage_, ds);
        for (const std::string& w : r.warnings)
          report(rib::Severity::Warning, {world.sourceFile, 0}, w);
      } catch (const output::OutputError& e) {
        report(rib::Severity::Error, {world.sourceFile, 0}, std::string("display: ") + e.what());
      }
    }
  }
  st.hostMs["display"] += msSince(t0);
  st.hostMs["frame"] += msSince(tFrame);
  st.peakBytes = ctx().memoryStats().peakBytes;
  st.device = ctx().deviceName();
  lastStats_ = st;
  ++frames_;
}

std::string Renderer::statsText() const {
  const FrameStats& s = lastStats_;
  std::ostringstream o;
  char buf[256];
  o << "device: " << s.device << "\n";
  std::snprintf(buf, sizeof buf,
                "primitives: %llu  grids: %llu  shaded points: %llu  micropolygons: %llu  "
                "samples: %llu\n",
                (unsigned long long)s.primitives, (unsigned long long)s.grids,
                (unsigned long long)s.shadedPoints, (unsigned long long)s.micropolygons,
                (unsigned long long)s.samples);
  o << buf;
  std::snprintf(buf, sizeof buf,
                "batches: %llu  shading groups: %llu  culled: %llu  eye-split discarded: %llu\n",
                (unsigned long long)s.batches, (unsigned long long)s.groups,
                (unsigned long long)s.culled, (unsigned long long)s.eyeSplitDiscarded);
  o << buf;
  double gpuTotal = 0;
  for (const auto& [name, ms] : s.gpuMs) gpuTotal += ms;
  o << "gpu ms:";
  for (const auto& [name, ms] : s.gpuMs) {
    std::snprintf(buf, sizeof buf, "  %s %.2f", name.c_str(), ms);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "  (total %.2f)\n", gpuTotal);
  o << buf << "host ms:";
  for (const auto& [name, ms] : s.hostMs) {
    std::snprintf(buf, sizeof buf, "  %s %.2f", name.c_str(), ms);
    o << buf;
  }
  o << "\n";
  std::snprintf(buf, sizeof buf, "peak memory: %.1f MiB\n", double(s.peakBytes) / (1 << 20));
  o << buf;
  return o.str();
}

}  // namespace tessera::render
