// GLSL sources shared by the runtime tests.
#pragma once

#include <cmath>
#include <string>

namespace facet::rt::test {

// The runner's interface (see facet/runtime/vulkan.h) around one expression of x, y, z.
inline constexpr const char* kSqrtKernel = R"(#version 450
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Inputs { float data[]; } inputs;
layout(std430, set = 0, binding = 1) writeonly buffer Outputs { float data[]; } outputs;
layout(push_constant) uniform Params { uint count; uint in_stride; uint out_stride; } params;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.count) return;
    uint base = i * params.in_stride;
    float x = inputs.data[base];
    float y = inputs.data[base + 1u];
    float z = inputs.data[base + 2u];
    precise float r = sqrt(x * y + z) / x;
    outputs.data[i * params.out_stride] = r;
    outputs.data[i * params.out_stride + 1u] = float(i);
}
)";

// kSqrtKernel reading its input as a uniform texel buffer, the binding facet's own kernels use
// (the runner's vec4 view of the records: texel t is floats 4t..4t+3; in_stride is pushed in
// floats, a multiple of 4), declared by `binding` (after `extension`, a line or none).
inline std::string sqrtTexelKernel(const std::string& binding, const std::string& extension = "") {
    return "#version 450\n" + extension + R"(layout(local_size_x = 64) in;
layout(set = 0, binding = 0) )" +
           binding + R"( inputs;
layout(std430, set = 0, binding = 1) writeonly buffer Outputs { float data[]; } outputs;
layout(push_constant) uniform Params { uint count; uint in_stride; uint out_stride; } params;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.count) return;
    vec4 r = texelFetch(inputs, int(i * (params.in_stride / 4u)));
    precise float v = sqrt(r.x * r.y + r.z) / r.x;
    outputs.data[i * params.out_stride] = v;
    outputs.data[i * params.out_stride + 1u] = float(i);
}
)";
}
// The two texel buffer forms: a samplerBuffer, and a textureBuffer (no sampler:
// GL_EXT_samplerless_texture_functions), which is a uniform texel buffer too.
inline const std::string kSqrtTexelKernel = sqrtTexelKernel("uniform samplerBuffer");
inline const std::string kSqrtTextureBufferKernel = sqrtTexelKernel(
    "uniform textureBuffer", "#extension GL_EXT_samplerless_texture_functions : require\n");

// What kSqrtKernel computes, on the CPU (built with -ffp-contract=off).
inline float sqrtKernelCpu(float x, float y, float z) {
    return std::sqrt(x * y + z) / x;
}

}  // namespace facet::rt::test
