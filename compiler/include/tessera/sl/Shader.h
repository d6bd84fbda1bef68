// What the SL compiler hands to the rest of Tessera: a compiled shader (parameter metadata +
// the GLSL module it links into shading groups + a standalone SPIR-V kernel), and the group
// linker that turns (displacement, surface, atmosphere, lights) into one compute kernel.
//
// API CONTRACT (docs/ARCHITECTURE.md): the runtime codes against this header; the compiler
// owner may extend it but must not change existing members.
#pragma once

#include <bit>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tessera/shading_abi.h"

namespace tessera::sl {

enum class ShaderKind { Surface, Displacement, Light, Volume, Imager };
enum class BaseType { Float, Point, Vector, Normal, Color, Matrix, String, Void };

const char* toString(ShaderKind);
const char* toString(BaseType);

struct ParamInfo {
  std::string name;
  BaseType type = BaseType::Float;
  bool varying = false;  // declared varying (else uniform)
  bool output = false;
  int arraySize = 0;         // 0: not an array
  uint32_t valueOffset = 0;  // word offset of the inline value in the parameter block
  uint32_t words = 1;        // words of the inline value (all elements)
  // The default as a constant when the compiler could fold it (floats per component, or
  // strings), and as SL text for tslc --info. A default that is not constant (e.g.
  // point "shader" (0,0,0)) is evaluated by the generated code when the runtime marks the
  // parameter TSL_DEFAULT in the block header.
  bool defaultIsConstant = false;
  std::vector<float> defaultFloats;
  std::vector<std::string> defaultStrings;
  std::string defaultText;
  // --- extensions (compiler owner) ---
  // A uniform string parameter that reaches a string operation of the shader body (concat,
  // format, match, == / != of strings, directly or through shader locals), or a uniform float
  // formatted by format(): linkGroup makes it a compile-time constant of the kernel when the
  // group is given the instance's values (GroupDesc::surfaceValues ...). A string that is only
  // passed on (texture, space or printf argument) is not specialised: it stays an interned id.
  bool specialised = false;
};

// The values a shader instance gives its specialised parameters (ParamInfo::specialised), by
// parameter name (strings: every element; floats: every element). A specialised parameter
// missing here takes its default, folded when it is constant.
struct InstanceValues {
  std::map<std::string, std::vector<std::string>> strings;
  std::map<std::string, std::vector<float>> floats;
  // The parameters whose values come from point-block rows on this instance (per-point
  // primitive variables, output rows): the kernel reads them per point. Every other
  // parameter is known to be inline or its default, so its decoding is grid-uniform.
  std::set<std::string> rows;
  // A text that differs exactly when the values differ (group cache keys).
  std::string key() const {
    std::string k;
    for (const auto& [n, v] : strings) {
      k += "s" + std::to_string(n.size()) + ":" + n + "=";
      for (const std::string& x : v) k += std::to_string(x.size()) + ":" + x;
      k += ";";
    }
    for (const auto& [n, v] : floats) {
      k += "f" + std::to_string(n.size()) + ":" + n + "=";
      for (float x : v) k += std::to_string(std::bit_cast<uint32_t>(x)) + ",";
      k += ";";
    }
    for (const std::string& n : rows) k += "r" + std::to_string(n.size()) + ":" + n + ";";
    return k;
  }
  bool operator==(const InstanceValues& o) const {
    return strings == o.strings && floats == o.floats && rows == o.rows;
  }
};

// Header word of a parameter the instance does not set: the generated code computes the
// shader's default value. (TSL_NONE = uniform inline value given; else a point-block row.)
inline constexpr uint32_t kParamDefault = 0xFFFFFFFEu;

struct CompiledShader {
  ShaderKind kind = ShaderKind::Surface;
  std::string name;
  std::string sourcePath;
  std::vector<ParamInfo> params;
  uint32_t paramBlockWords = 0;  // 1 + params.size() + inline value words
  std::string glslModule;        // functions to link into a group (see linkGroup)
  std::vector<uint32_t> spirv;   // standalone kernel of this shader alone (validation, tslc)
  std::vector<std::string> stringLiterals;  // bound to interned ids when linking
  bool usesDerivatives = false;
  const ParamInfo* param(const std::string& n) const;

  // --- extensions (compiler owner) ---
  // The preprocessed SL text (with `#line` markers) the shader was compiled from: linkGroup
  // re-analyses it with the whole group in view (message passing between the shaders, the
  // lights' output parameters, uniform string literals bound to interned ids).
  std::string preprocessedSource;
  uint64_t sourceHash = 0;  // hash of preprocessedSource (group cache keys)
  // Light shaders: true when the shader has illuminate/solar (else it is an ambient light:
  // only ambient() sees it).
  bool isNonAmbientLight = false;
  // No code path changes Oi to anything but Os (every assignment is `Oi = Os`): with Os = 1
  // the shaded surface is opaque, known before shading (closed-surface culling in the split).
  bool opacityIsOs = false;
};

struct Diagnostic {
  enum class Severity { Note, Warning, Error };
  Severity severity = Severity::Error;
  std::string file;
  int line = 0;    // 1-based; 0: no location
  int column = 0;  // 1-based
  std::string message;
  std::string sourceLine;         // the source line, for the caret display (may be empty)
  std::string str() const;        // "file:line:col: error: message"
  std::string formatted() const;  // str() + source line + caret line
};

struct CompileOptions {
  std::vector<std::string> includeDirs;                      // -I
  std::vector<std::pair<std::string, std::string>> defines;  // -D name[=value]
  bool buildSpirv = true;  // also build the standalone SPIR-V kernel (slower: glslang)
  bool validateSpirv = true;
  bool useCache = true;  // SPIR-V cache of tessera_spirv
  // spirv-opt's performance passes cost 10-50x glslang itself on generated kernels, and the
  // drivers (lavapipe's LLVM included) optimise anyway: off unless asked for.
  bool optimizeSpirv = false;
};

// Preprocesses, parses, checks and generates code for one .sl file holding one shader
// (functions may surround it). Returns null on error; `diags` receives every error and
// warning of the file (print them with Diagnostic::formatted()).
std::unique_ptr<CompiledShader> compileFile(const std::string& path, const CompileOptions& opts,
                                            std::vector<Diagnostic>& diags);
// Same for source text; `name` is the file name used in messages and relative includes.
std::unique_ptr<CompiledShader> compileSource(const std::string& source, const std::string& name,
                                              const CompileOptions& opts,
                                              std::vector<Diagnostic>& diags);
// Front end only (preprocess, parse, check): no code. With requireShader = false a file of
// functions only (a header) is accepted. Returns true when there were no errors.
bool checkSource(const std::string& source, const std::string& name, const CompileOptions& opts,
                 std::vector<Diagnostic>& diags, bool requireShader = true);
// Formats a list of diagnostics, one after the other.
std::string formatDiagnostics(const std::vector<Diagnostic>& diags);

struct GroupDesc {
  const CompiledShader* displacement = nullptr;
  const CompiledShader* surface = nullptr;
  const CompiledShader* atmosphere = nullptr;
  std::vector<const CompiledShader*> lights;  // TslLight.shaderType = index in this list
  // --- extensions (compiler owner) ---
  // Instance specialisation. Set: the member's specialised parameters (ParamInfo::specialised)
  // are compile-time constants of the kernel (concat/format/match and string comparisons fold,
  // an `if` on a folded condition keeps only the taken branch) and the kernel ignores their
  // parameter-block words. Unset: they are read from the parameter block (string comparisons
  // on interned ids; concat/format/match of them give "" / 0). lightValues[i] goes with
  // lights[i] (may be shorter than lights).
  std::optional<InstanceValues> displacementValues, surfaceValues, atmosphereValues;
  std::vector<std::optional<InstanceValues>> lightValues;
  // Uniform expressions of specialised members (those given values above) are computed once
  // per grid (a light's: once per light instance) by the kernel's uniform prologue
  // (GroupUniforms, shading_abi.h). false: every point computes them (A/B, tests);
  // TESSERA_SL_HOIST=0 in the environment does the same.
  bool hoistUniforms = true;
  // Set: every grid shaded with this group has exactly this light list (indices into the
  // frame's TslLight lights[], in order) and the kernel ignores TslGrid.lightList. Its light
  // loops then have a constant trip count and constant light indices, which lavapipe turns into
  // scalar loads of the lights' prologue slots (per-lane loads otherwise: ~5x the shading time
  // of the bench's plastic sphere). Unset: the list is read per grid.
  struct FixedLight {
    uint32_t instance = 0;  // index into lights[]
    uint32_t type = 0;      // its TslLight.shaderType
  };
  std::optional<std::vector<FixedLight>> fixedLights;
  // Whether the kernel writes N back to the point blocks (P is written only where a member
  // assigns it: otherwise the row already holds it). The renderer reads nothing but P, Ci
  // and Oi after shading and turns it off; tools that show N (tessera-shade) keep it.
  bool writeNormals = true;
};

// Returns the GLSL source of one compute kernel (local size TSL_MAX_GRID_POINTS, buffers and
// push constants of kernels/include/tessera/shading_abi.h) that shades every grid of a batch:
// displacement, then surface (whose illuminance loops call the lights), then atmosphere,
// writing Ci, Oi (and P where assigned, N unless GroupDesc::writeNormals is off) back to the
// point blocks. `intern` maps a string to its frame-wide id.
std::string linkGroup(const GroupDesc& group,
                      const std::function<uint32_t(const std::string&)>& intern);

// linkGroup + GLSL -> SPIR-V through tessera_spirv (cached on disk, keyed by the hash of the
// generated kernel, which covers the shaders, the lights and the interned ids), without
// spirv-opt (see CompileOptions::optimizeSpirv). Returns an empty vector and sets *error on
// failure.
std::vector<uint32_t> linkGroupSpirv(const GroupDesc& group,
                                     const std::function<uint32_t(const std::string&)>& intern,
                                     std::string* error);

// --- host queries (extension): attribute(), option(), rendererinfo(), textureinfo() ---
// Their answers depend on the primitive's attributes, the frame's options and texture files,
// all host-side and looked up by name: the linker collects each distinct query of a group and
// the kernel reads the answers from a per-grid query block in params[] at TslGrid.queries
// (TSL_NONE: no block; every query then returns 0). Slot q of the block is the word at
// `offset`: 1 when found (the value follows, `words` words laid out like a parameter value:
// float 1, triple 3, matrix 16, string 1 interned id, arrays element by element), 0 when not
// (the SL call returns 0 and leaves its output untouched).
enum class QueryFunction { Attribute, Option, RendererInfo, TextureInfo };
const char* toString(QueryFunction);

struct HostQuery {
  QueryFunction function = QueryFunction::Attribute;
  // The queried name (textureinfo: the texture name) as a literal, or, when nameParam >= 0,
  // the value of uniform string parameter nameParam (index in CompiledShader::params) of the
  // group's shader of kind nameShader (Surface, Displacement or Volume = atmosphere) on the
  // grid being shaded.
  std::string name;
  ShaderKind nameShader = ShaderKind::Surface;
  int nameParam = -1;
  std::string dataName;             // textureinfo: the field ("resolution", "type", ...)
  BaseType type = BaseType::Float;  // the output variable's type
  int arraySize = 0;                // 0: not an array
  uint32_t offset = 0;              // word offset of the slot's found flag in the block
  uint32_t words = 1;               // words of the value after the flag
};

// The uniform prologue of a linked group (shading_abi.h, "Uniform prologue"): words of
// binding 8 per grid and per light instance. Both 0: the kernel has no prologue, and binding 8
// may be any buffer.
struct GroupUniforms {
  uint32_t gridWords = 0, lightWords = 0;
  bool any() const { return gridWords + lightWords > 0; }
  // Words of one dispatch's region (numGrids grids, numLights light instances).
  uint64_t regionWords(uint32_t numGrids, uint32_t numLights) const {
    return uint64_t(numGrids) * gridWords + uint64_t(numLights) * lightWords;
  }
};

// What a linked group needs from the host besides its buffers: the answers to its host
// queries and the size of its uniform prologue's values.
struct GroupQueries {
  std::vector<HostQuery> queries;
  uint32_t blockWords = 0;  // size of the query block; 0: the group makes no host queries
  GroupUniforms uniforms;
  // The optional shading globals (TSL_GLOBAL_* bits, shading_abi.h) the kernel reads from the
  // point block: the dicer need not write the others' rows.
  uint32_t globalsRead = TSL_GLOBALS_ALL;
};

// linkGroup / linkGroupSpirv that also return the group's host queries.
std::string linkGroup(const GroupDesc& group,
                      const std::function<uint32_t(const std::string&)>& intern,
                      GroupQueries* queries);
std::vector<uint32_t> linkGroupSpirv(const GroupDesc& group,
                                     const std::function<uint32_t(const std::string&)>& intern,
                                     std::string* error, GroupQueries* queries);
// Also with the uniform prologue as a kernel of its own: where the group has uniform values
// (queries->uniforms.any()), `prologue` receives the kernel to dispatch with pc.prologue = 1
// and the returned shading kernel has no prologue in it (on lavapipe an untaken branch still
// costs its memory operations at every point); else `prologue` is left empty and the
// returned kernel is the same as the four-argument form's.
std::vector<uint32_t> linkGroupSpirv(const GroupDesc& group,
                                     const std::function<uint32_t(const std::string&)>& intern,
                                     std::string* error, GroupQueries* queries,
                                     std::vector<uint32_t>* prologue);

// printf() output of a shading dispatch: decodes the records of the messages buffer
// (binding 7, layout in shading_abi.h) into text, one record after the other, sorted by
// (primitive, grid, point) and in program order within a point. `stringOf` gives the text of an
// interned id (format strings and %s arguments). *lost (when given) receives the number of
// words that did not fit into the buffer.
std::string formatPrintfMessages(const uint32_t* words, size_t count,
                                 const std::function<std::string(uint32_t)>& stringOf,
                                 size_t* lost = nullptr);

// Serialised compiled shader (.tso): tslc writes it, the runtime reads it without source.
bool writeCompiledShader(const CompiledShader& s, const std::string& path, std::string* error);
std::unique_ptr<CompiledShader> readCompiledShader(const std::string& path, std::string* error);

}  // namespace tessera::sl
