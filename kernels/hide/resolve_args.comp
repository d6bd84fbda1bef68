#version 450
// resolve() step 3b: the indirect dispatch of resolve.comp from the number of contested
// sample words raster.comp listed (one invocation per sample of a word, at most 65535
// workgroups: the invocations loop over the rest).
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer ContestList { uint contestList[]; };
layout(push_constant) uniform Push { uint wordSamples, pad0, pad1, pad2; } pc;
void main() {
  uint groups = (contestList[0] * pc.wordSamples + 63u) / 64u;
  contestList[1] = min(groups, 65535u);
  contestList[2] = 1u;
  contestList[3] = 1u;
}
