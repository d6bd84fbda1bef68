#include "runtime/render/HostQueries.h"

#include <cstring>

#include "runtime/output/Display.h"
#include "runtime/state/GraphicsState.h"
#include "tessera/rib/Request.h"
#include "tessera/shading_abi.h"

#ifndef TESSERA_VERSION_STRING
#define TESSERA_VERSION_STRING "0.0.0"
#endif

namespace tessera::render {
namespace {

using sl::BaseType;

bool isTriple(BaseType t) {
  return t == BaseType::Point || t == BaseType::Vector || t == BaseType::Normal ||
         t == BaseType::Color;
}
uint32_t wordsPer(BaseType t) {
  return t == BaseType::Matrix ? 16 : isTriple(t) ? 3 : 1;
}
QueryValue floats(std::vector<float> f) {
  QueryValue v;
  v.arraySize = f.size() == 1 ? 0 : int(f.size());
  v.floats = std::move(f);
  return v;
}
QueryValue text(const std::string& s) {
  QueryValue v;
  v.type = BaseType::String;
  v.strings = {s};
  return v;
}
uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
// Row-vector matrices, row-major: p * (a * b) = (p * a) * b.
std::vector<float> multiply(const std::vector<float>& a, const float* b) {
  std::vector<float> c(16, 0.0f);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[size_t(i * 4 + j)] += a[size_t(i * 4 + k)] * b[k * 4 + j];
  return c;
}

}  // namespace

bool queryValueOf(const rib::Param& p, QueryValue* out) {
  QueryValue v;
  switch (p.decl.type) {
    case rib::ParamType::Float:
    case rib::ParamType::Integer:
      v.type = BaseType::Float;
      break;
    case rib::ParamType::String:
      v.type = BaseType::String;
      break;
    case rib::ParamType::Point:
      v.type = BaseType::Point;
      break;
    case rib::ParamType::Vector:
      v.type = BaseType::Vector;
      break;
    case rib::ParamType::Normal:
      v.type = BaseType::Normal;
      break;
    case rib::ParamType::Color:
      if (p.decl.colorComponents != 3) return false;
      v.type = BaseType::Color;
      break;
    case rib::ParamType::Matrix:
      v.type = BaseType::Matrix;
      break;
    case rib::ParamType::HPoint:
      return false;
  }
  // Undeclared values are typed by what they are (numbers: floats).
  if (!p.decl.declared) v.type = p.strings.empty() ? BaseType::Float : BaseType::String;
  size_t count;
  if (v.type == BaseType::String) {
    v.strings = p.strings;
    count = v.strings.size();
  } else {
    v.floats = p.floats;
    if (v.floats.empty())
      for (int i : p.ints) v.floats.push_back(float(i));
    if (v.floats.size() % wordsPer(v.type) != 0) return false;
    count = v.floats.size() / wordsPer(v.type);
  }
  if (count == 0) return false;
  // "float foo" is a float; "float[2] foo" (or several values) an array.
  v.arraySize = p.decl.arraySize > 1 || count > 1 ? int(count) : 0;
  *out = std::move(v);
  return true;
}

QueryValues standardAttributeValues() {
  QueryValues m;
  m["ShadingRate"] = floats({1.0f});
  m["Sides"] = floats({2.0f});
  m["Matte"] = floats({0.0f});
  m["displacementbound:sphere"] = floats({0.0f});
  m["displacementbound:coordinatesystem"] = text("object");
  return m;
}

QueryValues attributeValues(const state::Attributes& a) {
  QueryValues m;
  m["ShadingRate"] = floats({a.shadingRate});
  m["Sides"] = floats({float(a.sides)});
  m["Matte"] = floats({a.matte ? 1.0f : 0.0f});
  for (const auto& [type, value] : a.geometricApproximation)
    m["GeometricApproximation:" + type] = floats({value});
  // Standard attributes with defaults; given values (below) replace them.
  m["displacementbound:sphere"] = floats({a.displacementBound});
  m["displacementbound:coordinatesystem"] = text("object");
  for (const auto& [category, params] : a.user)
    for (const rib::Param& p : params) {
      QueryValue v;
      if (queryValueOf(p, &v)) m[category + ":" + p.name] = std::move(v);
    }
  return m;
}

QueryValues optionValues(const state::Options& o) {
  QueryValues m;
  m["Format"] = floats({float(o.xres), float(o.yres), o.pixelAspect});
  m["FrameAspectRatio"] = floats({o.effectiveFrameAspect()});
  m["CropWindow"] = floats({o.cropWindow[0], o.cropWindow[1], o.cropWindow[2], o.cropWindow[3]});
  m["DepthOfField"] = floats({o.depthOfField[0], o.depthOfField[1], o.depthOfField[2]});
  m["Shutter"] = floats({o.shutterOpen, o.shutterClose});
  m["Clipping"] = floats({o.nearClip, o.farClip});
  for (const auto& [category, params] : o.user)
    for (const rib::Param& p : params) {
      QueryValue v;
      if (queryValueOf(p, &v)) m[category + ":" + p.name] = std::move(v);
    }
  return m;
}

const QueryValues& rendererInfoValues() {
  static const QueryValues m = [] {
    QueryValues r;
    r["renderer"] = text("Tessera");
    r["versionstring"] = text(TESSERA_VERSION_STRING);
    std::vector<float> version(4, 0.0f);
    const char* s = TESSERA_VERSION_STRING;
    for (int i = 0; i < 4 && *s; ++i) {
      char* end = nullptr;
      version[size_t(i)] = float(std::strtol(s, &end, 10));
      s = *end == '.' ? end + 1 : end;
      if (end == s && *s != '\0') break;
    }
    r["version"] = floats(version);
    return r;
  }();
  return m;
}

TextureInfoCache::TextureInfoCache(std::function<std::string(const std::string&)> resolve,
                                   std::vector<float> currentToWorld)
    : resolve_(std::move(resolve)), currentToWorld_(std::move(currentToWorld)) {
  if (currentToWorld_.size() != 16)
    currentToWorld_ = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

const QueryValues* TextureInfoCache::find(const std::string& name) {
  auto it = cache_.find(name);
  if (it != cache_.end()) return it->second ? &*it->second : nullptr;
  std::optional<QueryValues>& entry = cache_[name];
  std::string path = resolve_ ? resolve_(name) : name;
  if (path.empty()) {
    warnings_.push_back("textureinfo(): texture \"" + name + "\" not found");
    return nullptr;
  }
  // Through the OpenImageIO module, loaded on first use: linking OpenImageIO here put its 261
  // libraries on the start-up path of every render (runtime/output/DisplayTiff.cpp).
  output::ImageHeader spec;
  std::string why;
  if (!output::readImageHeader(path, &spec, &why)) {
    warnings_.push_back("textureinfo(): cannot read texture \"" + path + "\": " + why);
    return nullptr;
  }
  QueryValues m;
  m["resolution"] = floats({float(spec.width), float(spec.height)});
  m["channels"] = floats({float(spec.channels)});
  // maketx's "textureformat": "Plain Texture", "Shadow", "CubeFace Shadow", "LatLong
  // Environment", "CubeFace Environment", "Volume Texture".
  const std::string& format = spec.textureFormat;
  m["type"] = text(format.find("Shadow") != std::string::npos        ? "shadow"
                   : format.find("Environment") != std::string::npos ? "environment"
                                                                     : "texture");
  if (spec.hasWorldToCamera) {
    QueryValue v;
    v.type = BaseType::Matrix;
    v.floats = multiply(currentToWorld_, spec.worldToCamera);
    m["viewingmatrix"] = v;
  }
  if (spec.hasWorldToScreen) {
    QueryValue v;
    v.type = BaseType::Matrix;
    v.floats = multiply(currentToWorld_, spec.worldToScreen);
    m["projectionmatrix"] = v;
  }
  entry = std::move(m);
  return &*entry;
}

std::vector<std::string> TextureInfoCache::takeWarnings() {
  std::vector<std::string> w;
  w.swap(warnings_);
  return w;
}

bool queryCompatible(const QueryValue& v, BaseType type, int arraySize) {
  if (v.arraySize != arraySize) return false;
  return v.type == type || (isTriple(v.type) && isTriple(type));
}

std::vector<uint32_t> queryBlock(const sl::GroupQueries& queries, const QueryContext& c) {
  std::vector<uint32_t> block(queries.blockWords, 0u);
  for (const sl::HostQuery& q : queries.queries) {
    std::optional<std::string> name = q.name;
    if (q.nameParam >= 0)
      name = c.stringParam ? c.stringParam(q.nameShader, q.nameParam) : std::nullopt;
    if (!name || q.offset + 1 + q.words > block.size()) continue;
    const QueryValues* table = nullptr;
    switch (q.function) {
      case sl::QueryFunction::Attribute:
        table = c.attributes;
        break;
      case sl::QueryFunction::Option:
        table = c.options;
        break;
      case sl::QueryFunction::RendererInfo:
        table = c.rendererInfo ? c.rendererInfo : &rendererInfoValues();
        break;
      case sl::QueryFunction::TextureInfo:
        table = c.textures ? c.textures->find(*name) : nullptr;
        name = q.dataName;
        break;
    }
    if (!table) continue;
    auto it = table->find(*name);
    if (it == table->end() || !queryCompatible(it->second, q.type, q.arraySize)) continue;
    const QueryValue& v = it->second;
    uint32_t* out = block.data() + q.offset;
    if (v.type == BaseType::String) {
      if (!c.intern || v.strings.size() * 1 != q.words) continue;
      for (size_t i = 0; i < v.strings.size(); ++i) out[1 + i] = c.intern(v.strings[i]);
    } else {
      if (v.floats.size() != q.words) continue;
      for (size_t i = 0; i < v.floats.size(); ++i) out[1 + i] = bits(v.floats[i]);
    }
    out[0] = 1u;
  }
  return block;
}

std::optional<std::string> paramBlockString(const sl::CompiledShader& shader,
                                            const std::vector<uint32_t>& params, uint32_t block,
                                            int param,
                                            const std::function<std::string(uint32_t)>& stringOf) {
  if (param < 0 || size_t(param) >= shader.params.size() || block == TSL_NONE) return std::nullopt;
  const sl::ParamInfo& p = shader.params[size_t(param)];
  if (p.type != BaseType::String || block + 1 + size_t(param) >= params.size()) return std::nullopt;
  uint32_t header = params[block + 1 + size_t(param)];
  if (header == TSL_NONE && block + p.valueOffset < params.size())
    return stringOf(params[block + p.valueOffset]);
  if (header == sl::kParamDefault && p.defaultIsConstant && !p.defaultStrings.empty())
    return p.defaultStrings[0];
  return std::nullopt;
}

FrameQueries::FrameQueries(const state::Options& options, TextureInfoCache* textures,
                           std::function<uint32_t(const std::string&)> intern)
    : options_(optionValues(options)), textures_(textures), intern_(std::move(intern)) {}

uint32_t FrameQueries::block(
    const sl::GroupQueries& queries, const state::Attributes& a,
    const std::function<std::optional<std::string>(sl::ShaderKind, int)>& stringParam,
    std::vector<uint32_t>* params) {
  if (queries.blockWords == 0) return TSL_NONE;
  auto it = attributes_.find(&a);
  if (it == attributes_.end()) it = attributes_.emplace(&a, attributeValues(a)).first;
  QueryContext c;
  c.attributes = &it->second;
  c.options = &options_;
  c.textures = textures_;
  c.stringParam = stringParam;
  c.intern = intern_;
  std::vector<uint32_t> b = queryBlock(queries, c);
  auto [at, inserted] = blocks_.emplace(b, uint32_t(params->size()));
  if (inserted) params->insert(params->end(), b.begin(), b.end());
  return at->second;
}

}  // namespace tessera::render
