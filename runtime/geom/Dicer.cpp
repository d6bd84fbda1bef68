#include "runtime/geom/Dicer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "compiler/spirv/GlslToSpirv.h"
#include "tessera/embedded.h"
#include "tessera/shading_abi.h"

namespace tessera::geom {
namespace {

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

std::string embedded(const char* path) {
  std::string_view s;
  if (!embedded::find_tessera_kernels(path, &s))
    throw vk::Error(std::string("embedded kernel source missing: ") + path);
  return std::string(s);
}

}  // namespace

std::vector<RowBinding> builtinRows(const Primitive& prim, bool attributeRows) {
  std::vector<RowBinding> rows;
  bool hasCs = false, hasOs = false;
  for (const PrimVar& v : prim.primvars) {
    if (!v.strings.empty()) continue;
    if (v.name == "Cs" && v.components == 3)
      rows.push_back({&v, TSL_ROW_CS, {}}), hasCs = true;
    else if (v.name == "Os" && v.components == 3)
      rows.push_back({&v, TSL_ROW_OS, {}}), hasOs = true;
    else if (v.name == "N" && v.components == 3)
      rows.push_back({&v, TSL_ROW_N, {}});
    else if (v.name == "s" && v.components == 1)
      rows.push_back({&v, TSL_ROW_S, {}});
    else if (v.name == "t" && v.components == 1)
      rows.push_back({&v, TSL_ROW_T, {}});
    else if (v.name == "st" && v.components == 2)
      rows.push_back({&v, TSL_ROW_S, {}});
  }
  // Without a primitive variable, Cs and Os get a row of the attributes' values (white and
  // opaque without attributes, the RISpec defaults: the dice kernels write no default of their
  // own), unless the caller passes those with the grid record (attributeRows false).
  if (!attributeRows) return rows;
  if (!hasCs) {
    const std::array<float, 3> c =
        prim.attributes ? prim.attributes->color : std::array<float, 3>{1, 1, 1};
    rows.push_back({nullptr, TSL_ROW_CS, {c[0], c[1], c[2]}});
  }
  if (!hasOs) {
    const std::array<float, 3> o =
        prim.attributes ? prim.attributes->opacity : std::array<float, 3>{1, 1, 1};
    rows.push_back({nullptr, TSL_ROW_OS, {o[0], o[1], o[2]}});
  }
  return rows;
}

uint32_t packPrimitive(const Primitive& prim, const std::vector<RowBinding>& rows,
                       std::vector<uint32_t>* w) {
  // On a 4-word boundary: the dice kernels fetch the record's head (and a quadric's parameters,
  // 24 words on) four words at a time.
  w->resize((w->size() + 3) / 4 * 4, 0);
  uint32_t base = uint32_t(w->size());
  w->resize(base + 24, 0);
  std::array<float, 16> m = prim.objectToCamera.toFloats();
  for (int i = 0; i < 16; ++i) (*w)[base + i] = bits(m[i]);
  (*w)[base + 16] = uint32_t(prim.quadric);
  auto pushFloats = [&](const float* f, size_t n) {
    uint32_t at = uint32_t(w->size());
    for (size_t i = 0; i < n; ++i) w->push_back(bits(f[i]));
    return at;
  };
  // P data
  if (prim.family == Family::Quadric) {
    std::array<float, 8> q = prim.quadricParams;
    if (prim.quadric == QuadricType::Sphere) {
      // The sphere's latitude range, in double precision here (GPU asin is coarse).
      double r = q[0];
      auto phi = [&](double z) { return r != 0 ? std::asin(std::clamp(z / r, -1.0, 1.0)) : 0.0; };
      q[4] = float(phi(q[1]));
      q[5] = float(phi(q[2]));
    }
    (*w)[base + 19] = pushFloats(q.data(), 8);
  } else {
    uint32_t at = uint32_t(w->size());
    for (const Vec3& p : prim.P) {
      w->push_back(bits(float(p.x)));
      w->push_back(bits(float(p.y)));
      w->push_back(bits(float(p.z)));
    }
    (*w)[base + 19] = at;
  }
  (*w)[base + 20] = uint32_t(w->size());
  (*w)[base + 21] = prim.faceWords();
  w->insert(w->end(), prim.faces.begin(), prim.faces.end());
  if (prim.family == Family::Bicubic) {
    (*w)[base + 22] = pushFloats(prim.ubasis.data(), 16);
    pushFloats(prim.vbasis.data(), 16);
  }
  // Primvar data, then the table.
  std::vector<std::array<uint32_t, 4>> table;
  for (const RowBinding& r : rows) {
    if (r.var) {
      uint32_t at = pushFloats(r.var->values.data(), r.var->values.size());
      table.push_back({r.row, uint32_t(r.var->components), uint32_t(r.var->interp), at});
    } else {
      uint32_t at = pushFloats(r.constant.data(), r.constant.size());
      table.push_back({r.row, uint32_t(r.constant.size()), uint32_t(Interp::Constant), at});
    }
  }
  // Sorted by interpolation class (stable: rows keep their order within a class), with each
  // class's end (see Dicer.h).
  std::stable_sort(table.begin(), table.end(),
                   [](const auto& a, const auto& b) { return a[2] < b[2]; });
  if (table.size() > 0xFFFF)
    throw vk::Error("dice: a primitive has more than 65535 primitive variables");
  auto end = [&](Interp i) {
    return uint32_t(std::count_if(table.begin(), table.end(),
                                  [&](const auto& t) { return t[2] <= uint32_t(i); }));
  };
  (*w)[base + 17] = end(Interp::Constant) | end(Interp::Uniform) << 16;
  (*w)[base + 23] = end(Interp::Varying) | uint32_t(table.size()) << 16;
  (*w)[base + 18] = uint32_t(w->size());
  for (const auto& t : table) w->insert(w->end(), t.begin(), t.end());
  return base;
}

std::array<uint32_t, kDiceGridWords> packDiceGrid(const GridDesc& g, uint32_t dataBase,
                                                  uint32_t primBase, bool flipNormals) {
  return {
      g.nu,       g.nv,       dataBase,   primBase,   g.face, flipNormals ? kDiceFlipNormals : 0u,
      bits(g.u0), bits(g.u1), bits(g.v0), bits(g.v1), 0,      0,
      0,          0,          0,          0};
}

std::string diceKernelSource(Family f, uint32_t globals, uint32_t quadrics) {
  std::string defines = f == Family::Bicubic ? "#define DICE_BICUBIC 1\n" : "";
  if (globals != TSL_GLOBALS_ALL)
    defines += "#define DICE_GLOBALS " + std::to_string(globals) + "\n";
  if (f == Family::Quadric && (quadrics & kAllQuadrics) != kAllQuadrics)
    defines += "#define DICE_QUADRICS " + std::to_string(quadrics & kAllQuadrics) + "u\n";
  return "#version 450\n" + defines + embedded("include/tessera/shading_abi.h") + "\n#line 1\n" +
         embedded("dice/common.glsl") + "\n#line 1\n" + embedded(familyKernel(f));
}

const vk::Pipeline& DiceKernels::pipeline(Family f) {
  auto& p = pipelines_[int(f)];
  if (!p) {
    spirv::GlslOptions o;
    o.name = familyKernel(f);
    spirv::GlslResult r = spirv::compileCompute(diceKernelSource(f, globals_, quadrics_), o);
    if (!r.ok) throw vk::Error(std::string("dice kernel ") + familyKernel(f) + ":\n" + r.log);
    vk::PipelineDesc d;
    d.name = familyKernel(f);
    d.spirv = std::move(r.spirv);
    d.numBuffers = 4;
    d.pushConstantBytes = 8;
    d.bindingKinds = {vk::BindingKind::TexelRgba32ui, vk::BindingKind::Storage,
                      vk::BindingKind::TexelR32ui, vk::BindingKind::TexelRgba32ui};
    p = ctx_.pipeline(d);
  }
  return *p;
}

void DiceKernels::record(vk::CommandList& cl, Family f, const vk::Buffer& grids, uint32_t first,
                         uint32_t count, const vk::Buffer& points, const vk::Buffer& prims) {
  if (!count) return;
  uint32_t push[2] = {first, count};
  vk::BufferRange bufs[4] = {grids, points, prims, prims};
  cl.dispatch(pipeline(f), bufs, push, sizeof(push), count);
}

}  // namespace tessera::geom
