// tessera-shade as a library: shades a W x H grid of points through a compiled shader (and
// lights) on the GPU and returns any global or output variable as float rows, the way OSL's
// testshade does. The tessera-shade tool (main.cpp) writes them to images; compiler tests call
// shade() directly.
//
// The points (document of record; `tessera-shade --help` repeats it):
//   point (i, j), i = 0..W-1 along x, j = 0..H-1 along y, is pixel (i, j) of every output
//   image (row j from the top).
//   u = i / (W-1), v = j / (H-1) (0 when W or H is 1); du = 1/(W-1), dv = 1/(H-1) (1 when 1)
//   s = u, t = v;  P = (u, v, 1) in "current" (= camera = world = object = shader) space,
//   the camera at the origin looking down +z;  N = Ng = (0, 0, -1) (facing the camera);
//   dPdu = (1, 0, 0), dPdv = (0, 1, 0);  I = P (E = origin);  Cs = Os = (1, 1, 1);
//   dPdtime = 0; time and dtime from the options.
//   "screen": perspective, (x/z, y/z), z mapped to [0,1] between near 0.01 and far 10000;
//   "NDC": = screen in x and y (so a grid point's NDC is (u, v)); "raster": NDC * (W, H).
// The image is split into grids of at most 16 x 16 points (one GPU workgroup each);
// derivatives are differences over neighbours within a grid (exact for the linear P, s, t).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tessera/sl/Shader.h"

namespace tessera::vk {
class Context;
}

namespace tessera::shade {

// A parameter value given to a shader instance ("--param Kd float 0.8").
struct ParamValue {
  std::string name;
  sl::BaseType type = sl::BaseType::Float;
  int arraySize = 0;          // 0: not an array
  std::vector<float> floats;  // all components of all elements
  std::vector<std::string> strings;
};

// Where a shader comes from: a .sl or .tso path, or SL source text, or a compiled shader.
struct ShaderRef {
  std::string path;                                    // .sl (compiled here) or .tso
  std::string source;                                  // SL text (when path is empty)
  std::string name = "shade.sl";                       // file name of `source` for messages
  std::shared_ptr<const sl::CompiledShader> compiled;  // used as is when set
  std::vector<ParamValue> params;
};

struct ShadeOptions {
  int width = 64, height = 64;
  ShaderRef shader;
  std::vector<ShaderRef> lights;
  // What to return: globals (Ci, Oi, P, N, Ng, I, Cs, Os, s, t, u, v, du, dv, dPdu, dPdv,
  // dPdtime) or output parameters of the shader.
  std::vector<std::string> outputs = {"Ci"};
  std::vector<std::string> includeDirs;
  std::vector<std::pair<std::string, std::string>> defines;
  float time = 0, dtime = 0;
  uint32_t frame = 0;
  uint32_t printfWords = 1u << 18;  // capacity of the printf buffer (records beyond are lost)
  // Host queries (runtime/render/HostQueries.h): attribute() and option() values by full name
  // ("--attribute user:foo float 3"), over the standard attributes and the options of a
  // width x height frame; textureinfo() looks texture names up in textureDirs, then as given.
  std::vector<ParamValue> attributes, options;
  std::vector<std::string> textureDirs;
  // The group's uniform prologue (sl::GroupDesc::hoistUniforms); false: computed per point.
  bool hoistUniforms = true;
  // The group's light list is fixed (sl::GroupDesc::fixedLights); false: read per grid.
  bool fixedLightList = true;
};

struct Output {
  std::string name;
  int channels = 1;
  std::vector<float> pixels;  // width * height * channels, row by row from the top
};

struct ShadeResult {
  bool ok = false;
  std::string error;     // compile/link messages or what went wrong
  std::string warnings;  // compiler warnings
  int width = 0, height = 0;
  std::vector<Output> outputs;  // in the order asked for
  std::string printed;          // printf() output, by grid (16 x 16 tile, row by row) and point
  size_t printLost = 0;         // words of printf records that did not fit
  const Output* find(const std::string& name) const;
  // Pixel (x, y) of an output, channel c.
  float at(const std::string& name, int x, int y, int c = 0) const;
};

// Shades through `context` (e.g. vk::testing::gpuContext() in tests).
ShadeResult shade(vk::Context& context, const ShadeOptions& options);
// Creates a Context (TESSERA_DEVICE, TESSERA_VALIDATION apply) for one call.
ShadeResult shade(const ShadeOptions& options);

// Options that shade SL source text (named `name` in messages) on a width x height grid.
ShadeOptions sourceOptions(const std::string& source, int width, int height,
                           const std::string& name = "shader.sl");

// Parses the values of a parameter of `type` ("float", "color", "point", "vector", "normal",
// "matrix", "string", with an optional "[N]"): the count of values the type needs is taken from
// `args` starting at *i. Returns false with *error set when the type or the values are bad.
bool parseParam(const std::string& name, const std::string& type,
                const std::vector<std::string>& args, size_t* i, ParamValue* out,
                std::string* error);

// Writes an output to an image file through OpenImageIO (.exr, .tif: float; .png, .jpg: 8 bit).
bool writeImage(const Output& o, int width, int height, const std::string& path,
                std::string* error);

}  // namespace tessera::shade
