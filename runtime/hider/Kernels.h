// Loading the hider's embedded GLSL kernels (kernels/hide, kernels/filter): textual
// #include "path" of other embedded files, host #defines, glslang through the SPIR-V cache.
#pragma once

#include <memory>
#include <string>

#include "runtime/vk/Context.h"

namespace tessera::hider {

// The embedded source of `path` ("hide/sample.comp") with its #include lines expanded and
// `defines` inserted after #version. Throws vk::Error when a file is missing.
std::string kernelSource(const std::string& path, const std::string& defines);

// Compiles (cached) and builds the pipeline; throws vk::Error with glslang's log on failure.
// `kinds`: the bindings' kinds (vk::BindingKind) where some are texel buffers; empty: all
// storage buffers.
std::shared_ptr<vk::Pipeline> kernel(vk::Context& ctx, const std::string& path,
                                     const std::string& defines, uint32_t numBuffers,
                                     uint32_t pushBytes, std::vector<vk::BindingKind> kinds = {});

// 0 box, 1 triangle, 2 catmull-rom, 3 gaussian, 4 sinc, 5 disk, 6 mitchell; -1 unknown.
int filterIdFromName(const std::string& name);

}  // namespace tessera::hider
