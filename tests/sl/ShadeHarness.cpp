#include "ShadeHarness.h"

#include <gtest/gtest.h>

#include <cstring>

#include "compiler/shade/ShadingBindings.h"
#include "runtime/vk/testing/GpuTest.h"

namespace tessera::sl::testing {

using tessera::abi::TslGrid;
using tessera::abi::TslLight;
using tessera::abi::TslShadePush;
namespace vkt = tessera::vk::testing;

ShadeInput::ShadeInput() {
  for (auto& m : fixed) {
    m.fill(0.f);
    m[0] = m[5] = m[10] = m[15] = 1.f;
  }
}

void ShadeInput::resize(uint32_t nu_, uint32_t nv_, uint32_t rows) {
  nu = nu_;
  nv = nv_;
  numRows = rows;
  block.assign(size_t(rows) * TSL_MAX_GRID_POINTS, 0.f);
}

void ShadeInput::regularGrid(uint32_t nu_, uint32_t nv_) {
  if (block.size() < size_t(numRows) * TSL_MAX_GRID_POINTS || nu != nu_ || nv != nv_)
    resize(nu_, nv_, numRows);
  float du = nu_ > 1 ? 1.f / float(nu_ - 1) : 1.f, dv = nv_ > 1 ? 1.f / float(nv_ - 1) : 1.f;
  for (uint32_t j = 0; j < nv_; ++j)
    for (uint32_t i = 0; i < nu_; ++i) {
      uint32_t k = j * nu_ + i;
      float u = float(i) * du, v = float(j) * dv;
      at(TSL_ROW_U, k) = u;
      at(TSL_ROW_V, k) = v;
      at(TSL_ROW_DU, k) = du;
      at(TSL_ROW_DV, k) = dv;
      at(TSL_ROW_S, k) = u;
      at(TSL_ROW_T, k) = v;
      set3(TSL_ROW_P, k, u, v, 1.f);
      set3(TSL_ROW_N, k, 0, 0, -1);
      set3(TSL_ROW_NG, k, 0, 0, -1);
      set3(TSL_ROW_DPDU, k, 1, 0, 0);
      set3(TSL_ROW_DPDV, k, 0, 1, 0);
      set3(TSL_ROW_CS, k, 1, 1, 1);
      set3(TSL_ROW_OS, k, 1, 1, 1);
    }
}

namespace {

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

}  // namespace

ShadeOutput shade(const ShadeInput& in) {
  ShadeOutput out;
  std::map<std::string, uint32_t> ids;
  auto intern = [&](const std::string& s) {
    auto it = ids.find(s);
    if (it != ids.end()) return it->second;
    uint32_t id = uint32_t(ids.size()) + 1;
    ids[s] = id;
    return id;
  };
  GroupDesc g;
  g.displacement = in.displacement.shader;
  g.surface = in.surface.shader;
  g.atmosphere = in.atmosphere.shader;
  std::vector<uint32_t> lightType;
  for (const Instance& l : in.lights) {
    uint32_t t = 0;
    while (t < g.lights.size() && g.lights[t] != l.shader) ++t;
    if (t == g.lights.size()) g.lights.push_back(l.shader);
    lightType.push_back(t);
  }
  std::vector<uint32_t> params, lightLists;
  auto block = [&](const Instance& inst) -> uint32_t {
    if (!inst.shader) return TSL_NONE;
    const CompiledShader& s = *inst.shader;
    uint32_t base = uint32_t(params.size());
    params.resize(base + s.paramBlockWords, 0);
    params[base] = inst.shaderMatrix;
    for (size_t i = 0; i < s.params.size(); ++i) {
      const ParamInfo& p = s.params[i];
      uint32_t& h = params[base + 1 + i];
      auto v = inst.values.find(p.name);
      auto st = inst.strings.find(p.name);
      auto r = inst.rows.find(p.name);
      if (v != inst.values.end()) {
        h = TSL_NONE;
        EXPECT_EQ(v->second.size(), p.words) << p.name;
        for (size_t w = 0; w < p.words && w < v->second.size(); ++w)
          params[base + p.valueOffset + w] = bits(v->second[w]);
      } else if (st != inst.strings.end()) {
        h = TSL_NONE;
        params[base + p.valueOffset] = intern(st->second);
      } else if (r != inst.rows.end()) {
        h = r->second;
      } else {
        h = kParamDefault;
      }
    }
    return base;
  };
  TslGrid grid{};
  grid.nu = in.nu;
  grid.nv = in.nv;
  grid.dataBase = 0;
  grid.numRows = in.numRows;
  grid.surfaceParams = block(in.surface);
  grid.displacementParams = block(in.displacement);
  grid.atmosphereParams = block(in.atmosphere);
  grid.objectToCurrent = in.objectToCurrent;
  grid.flags = in.flags;
  grid.primitive = 1;
  std::vector<TslLight> lights;
  for (size_t i = 0; i < in.lights.size(); ++i) {
    TslLight l{};
    l.shaderType = lightType[i];
    l.params = block(in.lights[i]);
    l.flags = in.lights[i].on ? TSL_LIGHT_ON : 0;
    l.categories = TSL_NONE;
    if (!in.lights[i].categories.empty()) {
      l.categories = uint32_t(lightLists.size());
      lightLists.push_back(uint32_t(in.lights[i].categories.size()));
      for (auto& c : in.lights[i].categories) lightLists.push_back(intern(c));
    }
    lights.push_back(l);
  }
  grid.lightList = uint32_t(lightLists.size());
  lightLists.push_back(uint32_t(in.lights.size()));
  for (size_t i = 0; i < in.lights.size(); ++i) lightLists.push_back(uint32_t(i));
  if (lights.empty()) lights.push_back(TslLight{});
  if (params.empty()) params.push_back(0);

  std::vector<float> matrices;
  for (auto& m : in.fixed) matrices.insert(matrices.end(), m.begin(), m.end());
  for (auto& m : in.matrices) matrices.insert(matrices.end(), m.begin(), m.end());

  out.glsl = linkGroup(g, intern);
  EXPECT_FALSE(out.glsl.empty());
  if (out.glsl.empty()) return out;
  // Spaces after linking, so every literal of the group has its id.
  for (auto& [name, idx] : in.spaces) intern(name);
  std::vector<uint32_t> spaces(ids.size() + 2, TSL_NONE);
  for (auto& [name, idx] : in.spaces) spaces[ids[name]] = idx;

  std::vector<TslGrid> grids{grid};
  std::vector<uint32_t> messages(4096, 0);
  messages[1] = uint32_t(messages.size());
  auto bGrids = vkt::upload(grids), bPoints = vkt::upload(in.block), bParams = vkt::upload(params),
       bLights = vkt::upload(lights), bLists = vkt::upload(lightLists),
       bMats = vkt::upload(matrices), bSpaces = vkt::upload(spaces), bMsgs = vkt::upload(messages),
       bUniforms = vkt::upload(std::vector<uint32_t>(4, 0u));  // no prologue here
  TslShadePush push{};
  push.firstGrid = 0;
  push.numGrids = 1;
  push.time = 0;
  push.dtime = 0;
  try {
    // The bindings of shading_abi.h: params again as a texel buffer after the uniforms.
    std::vector<vk::BindingKind> kinds = shadingGroupBindingKinds();
    vkt::runCompute(
        out.glsl,
        {bGrids, bPoints, bParams, bLights, bLists, bMats, bSpaces, bMsgs, bUniforms, bParams},
        &push, sizeof push, {1}, "sl_group", kinds);
  } catch (std::exception& e) {
    ADD_FAILURE() << e.what();
    return out;
  }
  out.block = vkt::download<float>(bPoints);
  std::vector<uint32_t> msgs = vkt::download<uint32_t>(bMsgs);
  std::map<uint32_t, std::string> names;
  for (auto& [str, id] : ids) names[id] = str;
  out.printed =
      formatPrintfMessages(msgs.data(), msgs.size(), [&](uint32_t id) { return names[id]; });
  return out;
}

std::unique_ptr<CompiledShader> compileOrFail(const std::string& source, const std::string& name) {
  std::vector<Diagnostic> diags;
  CompileOptions o;
  o.buildSpirv = false;
  auto s = compileSource(source, name, o, diags);
  EXPECT_TRUE(s) << formatDiagnostics(diags);
  return s;
}

std::unique_ptr<CompiledShader> compileStandardOrFail(const std::string& name) {
  std::vector<Diagnostic> diags;
  CompileOptions o;
  o.buildSpirv = false;
  auto s = compileFile(std::string(TESSERA_SOURCE_DIR) + "/shaders/" + name + ".sl", o, diags);
  EXPECT_TRUE(s) << formatDiagnostics(diags);
  return s;
}

}  // namespace tessera::sl::testing
