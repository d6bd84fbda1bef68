// GLSL generation for a shading group: the shaders of one primitive (displacement, surface,
// atmosphere, lights), each checked by Sema with its own name prefix, into one compute kernel
// of local size TSL_MAX_GRID_POINTS that follows kernels/include/tessera/shading_abi.h.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "compiler/frontend/Ast.h"
#include "compiler/frontend/Source.h"

namespace tessera::sl {

struct GroupMember {
  std::string prefix;             // "d_", "s_", "a_", "l0_", ...
  Module* module = nullptr;       // checked with SemaOptions{prefix}
  std::vector<ParamInfo> params;  // with value offsets (layoutParams)
  Diagnostics* diags = nullptr;   // messages about this shader (its source files)
  // Instance specialisation (GroupDesc::surfaceValues ...): specialised parameters are
  // compile-time constants (compiler/link/Fold.h). Null: they are read from the block.
  const InstanceValues* values = nullptr;
};

struct GroupInput {
  GroupMember* displacement = nullptr;
  GroupMember* surface = nullptr;
  GroupMember* atmosphere = nullptr;
  std::vector<GroupMember*> lights;  // TslLight.shaderType = index
  std::function<uint32_t(const std::string&)> intern;
  GroupQueries* queries = nullptr;  // out (when set): the group's host queries (Queries.h)
  // The uniform prologue for specialised members (GroupDesc::hoistUniforms); its layout goes
  // to queries->uniforms.
  bool hoistUniforms = true;
  const std::vector<GroupDesc::FixedLight>* fixedLights = nullptr;  // GroupDesc::fixedLights
  bool writeNormals = true;                                         // GroupDesc::writeNormals
};

// Fills valueOffset/words and returns the parameter block size in words.
uint32_t layoutParams(std::vector<ParamInfo>& params);

// The whole kernel. Errors (string operations that cannot be resolved, ...) go to diags.
std::string generateKernel(const GroupInput& group, Diagnostics& diags);

}  // namespace tessera::sl
