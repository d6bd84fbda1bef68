// The micropolygon pool (layout in common.glsl) as the sampling kernels read it: texel buffers
// at bindings 0-3 (lavapipe gathers texelFetch for all lanes at once, storage-buffer loads go
// lane by lane; on GPUs the reads go through the texture cache). project.comp writes the pool
// as storage buffers; the host binds the same buffers as texels here (vk::BindingKind).
layout(binding = 0) uniform samplerBuffer hideVerts0Tex;   // RGBA32F
layout(binding = 1) uniform samplerBuffer hideVerts1Tex;   // RGBA32F
layout(binding = 2) uniform samplerBuffer hideVerts2Tex;   // R32F
layout(binding = 3) uniform usamplerBuffer hideGridInfoTex;  // RGBA32UI

vec4 hideVerts0(uint v) { return texelFetch(hideVerts0Tex, int(v)); }
vec4 hideVerts1(uint v) { return texelFetch(hideVerts1Tex, int(v)); }
float hideVerts2(uint v) { return texelFetch(hideVerts2Tex, int(v)).x; }
uvec4 hideGridInfo(uint slot) { return texelFetch(hideGridInfoTex, int(slot)); }
