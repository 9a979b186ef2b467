#version 450
// facet compute harness for {{NAME}}: evaluates one sample record per invocation.
// Record layout (floats): N.xyz L.xyz V.xyz, T.xyz where the model reads T, then each
// parameter's lanes in order, padded to whole vec4s (in_stride, in floats, a multiple of 4:
// RecordLayout::deviceRecordFloats; the runner leaves T out on upload, KernelRecord);
// the result is one vec4 (rgb, then 0) every out_stride floats (a multiple of 4). The records
// are read as vec4 texels of a uniform texel buffer (the runner's R32G32B32A32_SFLOAT view of
// them: the same bits), which lavapipe reads about twice as fast as a storage buffer: it loads
// a storage buffer lane by lane, a branch per lane, and a texel buffer by one gather
// (bench/vulkan_bench.cpp). The results are whole vec4s of a storage buffer.
layout(local_size_x = 64) in;

layout(set = 0, binding = 0) uniform samplerBuffer facet_in;
layout(std430, set = 0, binding = 1) writeonly buffer FacetOut { vec4 facet_out[]; };
layout(push_constant) uniform FacetPush {
    uint count;
    uint in_stride;
    uint out_stride;
} facet_push;

{{PRELUDE}}
{{FUNCTION}}
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= facet_push.count) return;
    uint b = i * (facet_push.in_stride / 4u);  // the record's first texel
{{LOAD_RECORD}}    FacetGeometry g;
{{LOAD_GEOMETRY}}{{LOAD_PARAMS}}    vec3 f = {{CALL}};
    facet_out[i * (facet_push.out_stride / 4u)] = vec4(f, 0.0);
}
