#version 450
// Hand-written baseline of facet's `standard` model (templates/terms/models.facet): GGX
// metallic-roughness, written by hand from the formulas of its terms, not generated.
//   f = base / PI * (1 - metallic) + F * Vis * D        (0 unless NoL > 0 and NoV > 0)
//   alpha = roughness^2, f0 = mix(0.04, base, metallic)
//   D   = a2 / (PI d^2), a2 = max(alpha^2, 1e-18), d = (1 - c^2) + c^2 a2, c = clamp(NoH, 0, 1)
//         (ggx, distribution.facet)
//   Vis = 0.5 / max(NoL sqrt(NoV^2 (1 - a2) + a2) + NoV sqrt(NoL^2 (1 - a2) + a2), 1e-20),
//         a2 = alpha^2 (smith_ggx_correlated's visibility form, geometry.facet)
//   F   = f0 + (1 - f0) (1 - clamp(LoH, 0, 1))^5      (schlick, fresnel.facet)
//   H = normalize(L + V); NoL = dot(N, L), NoV = dot(N, V), NoH = dot(N, H), LoH = dot(L, H).
// As an application writes it: vec4-aligned records (64 bytes in, 16 out), no `precise`
// (the compiler may fuse and reorder), the fifth power as two squarings and a product.
layout(local_size_x = 64) in;

struct Record {
    vec4 n_roughness;  // N.xyz, roughness
    vec4 l_metallic;   // L.xyz, metallic
    vec4 v;            // V.xyz, unused
    vec4 base_color;   // rgb, unused
};
layout(std430, set = 0, binding = 0) readonly buffer In { Record records[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Out { vec4 results[]; };
layout(push_constant) uniform Push { uint count; } push;

const float PI = 3.14159265358979;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    Record r = records[i];
    vec3 N = r.n_roughness.xyz, L = r.l_metallic.xyz, V = r.v.xyz;
    float roughness = r.n_roughness.w, metallic = r.l_metallic.w;
    vec3 base = r.base_color.rgb;

    float NoL = dot(N, L), NoV = dot(N, V);
    if (!(NoL > 0.0 && NoV > 0.0)) {  // the horizon rule
        results[i] = vec4(0.0);
        return;
    }
    vec3 H = normalize(L + V);
    float NoH = dot(N, H);
    float c = clamp(NoH, 0.0, 1.0);
    // As facet's accuracy rewrites (docs/ACCURACY.md): LoH = |L + V| / 2 (half_angle) and
    // 1 - NoH^2 = |N x H|^2 for NoH in [0, 1] (lagrange, Filament's form).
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
