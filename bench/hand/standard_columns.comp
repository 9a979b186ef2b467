#version 450
// The same hand-written `standard` model as standard.comp (see its header for the formulas),
// over a column layout: one binding per input column (structure of arrays), so consecutive
// invocations read consecutive floats. Measured beside standard.comp to choose the record
// layout lavapipe reads fastest (bench/vulkan_bench.cpp).
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer C0 { float nx[]; };
layout(std430, set = 0, binding = 1) readonly buffer C1 { float ny[]; };
layout(std430, set = 0, binding = 2) readonly buffer C2 { float nz[]; };
layout(std430, set = 0, binding = 3) readonly buffer C3 { float lx[]; };
layout(std430, set = 0, binding = 4) readonly buffer C4 { float ly[]; };
layout(std430, set = 0, binding = 5) readonly buffer C5 { float lz[]; };
layout(std430, set = 0, binding = 6) readonly buffer C6 { float vx[]; };
layout(std430, set = 0, binding = 7) readonly buffer C7 { float vy[]; };
layout(std430, set = 0, binding = 8) readonly buffer C8 { float vz[]; };
layout(std430, set = 0, binding = 9) readonly buffer C9 { float cr[]; };
layout(std430, set = 0, binding = 10) readonly buffer C10 { float cg[]; };
layout(std430, set = 0, binding = 11) readonly buffer C11 { float cb[]; };
layout(std430, set = 0, binding = 12) readonly buffer C12 { float metal[]; };
layout(std430, set = 0, binding = 13) readonly buffer C13 { float rough[]; };
layout(std430, set = 0, binding = 14) writeonly buffer Out { vec4 results[]; };
layout(push_constant) uniform Push { uint count; } push;

const float PI = 3.14159265358979;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    vec3 N = vec3(nx[i], ny[i], nz[i]), L = vec3(lx[i], ly[i], lz[i]);
    vec3 V = vec3(vx[i], vy[i], vz[i]), base = vec3(cr[i], cg[i], cb[i]);
    float roughness = rough[i], metallic = metal[i];

    float NoL = dot(N, L), NoV = dot(N, V);
    if (!(NoL > 0.0 && NoV > 0.0)) {  // the horizon rule
        results[i] = vec4(0.0);
        return;
    }
    vec3 H = normalize(L + V);
    float NoH = dot(N, H);
    float c = clamp(NoH, 0.0, 1.0);
    // As facet's accuracy rewrites (standard.comp): LoH = |L + V| / 2, 1 - NoH^2 = |N x H|^2.
    float LoH = clamp(0.5 * length(L + V), 0.0, 1.0);
    vec3 NxH = cross(N, H);
    float sin2 = (NoH >= 0.0 && NoH <= 1.0) ? dot(NxH, NxH) : 1.0 - c * c;
    float alpha = roughness * roughness;
    float a2 = alpha * alpha;

    float a2d = max(a2, 1e-18);
    float c2 = c * c;
    float d = sin2 + c2 * a2d;
    float D = a2d / (PI * d * d);

    float vis = 0.5 / max(NoL * sqrt(NoV * NoV * (1.0 - a2) + a2) +
                          NoV * sqrt(NoL * NoL * (1.0 - a2) + a2), 1e-20);

    vec3 f0 = mix(vec3(0.04), base, metallic);
    float m = 1.0 - LoH;
    float m2 = m * m;
    vec3 F = f0 + (1.0 - f0) * (m2 * m2 * m);

    results[i] = vec4(base / PI * (1.0 - metallic) + F * (vis * D), 0.0);
}
