#version 450
// facet compute harness for {{NAME}}: evaluates one sample record per invocation.
// Record layout (floats): N.xyz L.xyz V.xyz T.xyz, then each parameter's lanes in order.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer FacetIn { float facet_in[]; };
layout(std430, set = 0, binding = 1) writeonly buffer FacetOut { float facet_out[]; };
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
    uint b = i * facet_push.in_stride;
    FacetGeometry g;
    g.N = vec3(facet_in[b + 0u], facet_in[b + 1u], facet_in[b + 2u]);
    g.L = vec3(facet_in[b + 3u], facet_in[b + 4u], facet_in[b + 5u]);
    g.V = vec3(facet_in[b + 6u], facet_in[b + 7u], facet_in[b + 8u]);
    g.T = vec3(facet_in[b + 9u], facet_in[b + 10u], facet_in[b + 11u]);
{{LOAD_PARAMS}}    vec3 f = {{CALL}};
    uint o = i * facet_push.out_stride;
    facet_out[o + 0u] = f.r;
    facet_out[o + 1u] = f.g;
    facet_out[o + 2u] = f.b;
}
