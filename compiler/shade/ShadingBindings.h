// The pipeline of a shading-group kernel as the Vulkan core builds it: the bindings of
// shading_abi.h (binding TSL_BINDING_PARAMS_TEXEL is params again, as a texel buffer; the rest
// are storage buffers) and its push constants. One place for the renderer, tessera-shade, the
// test harness and the compile-time bench.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "runtime/vk/Context.h"
#include "tessera/shading_abi.h"

namespace tessera::sl {

inline std::vector<vk::BindingKind> shadingGroupBindingKinds() {
  std::vector<vk::BindingKind> kinds(TSL_SHADE_BINDINGS, vk::BindingKind::Storage);
  kinds[TSL_BINDING_PARAMS_TEXEL] = vk::BindingKind::TexelR32ui;
  return kinds;
}

inline vk::PipelineDesc shadingGroupPipeline(std::string name, std::vector<uint32_t> spirv) {
  vk::PipelineDesc desc;
  desc.name = std::move(name);
  desc.spirv = std::move(spirv);
  desc.numBuffers = TSL_SHADE_BINDINGS;
  desc.pushConstantBytes = sizeof(abi::TslShadePush);
  desc.bindingKinds = shadingGroupBindingKinds();
  return desc;
}

}  // namespace tessera::sl
