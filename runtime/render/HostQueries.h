// Answers to a shading group's host queries (tessera/sl/Shader.h, GroupQueries):
// attribute(), option(), rendererinfo() and textureinfo() are looked up here, on the host,
// per primitive (its attribute state) and per frame (the options), and written as the grid's
// query block into params[] (TslGrid.queries, kernels/include/tessera/shading_abi.h).
//
// Names (RISpec 3.2 tables 15.4-15.6, PRMan):
//   attribute: "ShadingRate" float, "Sides" float, "Matte" float,
//     "GeometricApproximation:motionfactor" float, "displacementbound:sphere" float,
//     "displacementbound:coordinatesystem" string, "identifier:name" string, and every
//     Attribute "<category>" "<name>" value as "<category>:<name>" ("user:foo").
//   option: "Format" float[3] (xres, yres, pixel aspect), "FrameAspectRatio" float,
//     "CropWindow" float[4], "DepthOfField" float[3] (fstop, focal length, focal distance),
//     "Shutter" float[2], "Clipping" float[2], and every Option "<category>" "<name>" value as
//     "<category>:<name>".
//   rendererinfo: "renderer" string, "version" float[4], "versionstring" string.
//   textureinfo: "resolution" float[2], "type" string ("texture", "shadow", "environment"),
//     "channels" float, "viewingmatrix" and "projectionmatrix" matrix (current space -> the
//     texture's camera / screen space), read from the file's header with OpenImageIO.
// A query succeeds when the value exists and its type fits the output variable: the same
// array length and the same type, where point, vector, normal and colour are interchangeable
// and an integer RIB value counts as a float. Values are returned as given (user point
// attributes are not transformed).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tessera/sl/Shader.h"

namespace tessera::rib {
struct Param;
}
namespace tessera::state {
struct Attributes;
struct Options;
}  // namespace tessera::state

namespace tessera::render {

// A typed value as a query sees it.
struct QueryValue {
  sl::BaseType type = sl::BaseType::Float;
  int arraySize = 0;          // 0: not an array
  std::vector<float> floats;  // every component of every element (matrices: 16 each)
  std::vector<std::string> strings;
};
using QueryValues = std::map<std::string, QueryValue>;

// The query value of a RIB parameter, typed by its declaration (integers become floats);
// false when it has no SL type (hpoint) or no values.
bool queryValueOf(const rib::Param& p, QueryValue* out);

// Everything attribute() can read from an attribute state; option() from the options;
// rendererinfo().
QueryValues attributeValues(const state::Attributes& a);
// The standard attributes at their defaults (what attributeValues() of a fresh state gives).
QueryValues standardAttributeValues();
QueryValues optionValues(const state::Options& o);
const QueryValues& rendererInfoValues();

// textureinfo(): the header of each texture file, read once. `resolve` maps a texture name to
// a file ("" when not found, e.g. through Option "searchpath" "texture"); `currentToWorld` is
// the frame's current -> world transform (row-vector form, 16 floats) for the matrices.
class TextureInfoCache {
 public:
  TextureInfoCache(std::function<std::string(const std::string&)> resolve,
                   std::vector<float> currentToWorld);
  // The fields of a texture, or null when it is missing or unreadable (one warning each, see
  // takeWarnings()).
  const QueryValues* find(const std::string& name);
  // Warnings since the last call ("textureinfo(): texture \"x.tx\" not found ...").
  std::vector<std::string> takeWarnings();

 private:
  std::function<std::string(const std::string&)> resolve_;
  std::vector<float> currentToWorld_;
  std::map<std::string, std::optional<QueryValues>> cache_;
  std::vector<std::string> warnings_;
};

struct QueryContext {
  const QueryValues* attributes = nullptr;
  const QueryValues* options = nullptr;
  const QueryValues* rendererInfo = nullptr;  // null: rendererInfoValues()
  TextureInfoCache* textures = nullptr;
  // The value of uniform string parameter `param` of the group's shader of `kind` on this
  // primitive (HostQuery::nameParam); nullopt when unknown (the query then fails).
  std::function<std::optional<std::string>(sl::ShaderKind kind, int param)> stringParam;
  std::function<uint32_t(const std::string&)> intern;
};

// The query block of one primitive: queries.blockWords words (found flags and values).
std::vector<uint32_t> queryBlock(const sl::GroupQueries& queries, const QueryContext& context);

// The value of string parameter `param` of `shader` in a parameter block written for it
// (header TSL_NONE: the inline interned id, read through `stringOf`; kParamDefault: the
// constant default); nullopt when neither is known.
std::optional<std::string> paramBlockString(const sl::CompiledShader& shader,
                                            const std::vector<uint32_t>& params, uint32_t block,
                                            int param,
                                            const std::function<std::string(uint32_t)>& stringOf);

// The queries of one frame: options and renderer information once, attribute values once per
// attribute state, identical blocks shared.
class FrameQueries {
 public:
  FrameQueries(const state::Options& options, TextureInfoCache* textures,
               std::function<uint32_t(const std::string&)> intern);
  // Appends (or reuses) the query block of a primitive with attributes `a` to `params`; returns
  // its word offset, or TSL_NONE when the group makes no queries.
  uint32_t block(const sl::GroupQueries& queries, const state::Attributes& a,
                 const std::function<std::optional<std::string>(sl::ShaderKind, int)>& stringParam,
                 std::vector<uint32_t>* params);

 private:
  QueryValues options_;
  TextureInfoCache* textures_;
  std::function<uint32_t(const std::string&)> intern_;
  std::map<const state::Attributes*, QueryValues> attributes_;
  std::map<std::vector<uint32_t>, uint32_t> blocks_;
};

// Whether a found value fills an output of `type` / `arraySize`.
bool queryCompatible(const QueryValue& v, sl::BaseType type, int arraySize);

}  // namespace tessera::render
