#version 450
// facet sweep harness for {{NAME}}: generates its own samples (the sweep stream,
// generator/include/facet/sweep.h) from the seed and each sample's index, evaluates the model
// and reduces the results on the device (VulkanContext::sweep, runtime/src/vulkan/run.cpp).
// Workgroup w covers samples [w * 64 * per_invocation, (w + 1) * 64 * per_invocation) of the
// chunk, invocation l the samples w * 64 * per_invocation + j * 64 + l; it writes two uvec4:
//   (max relative error bits, its sample index, NaN count, Inf count)
//   (negative count, largest finite |f| bits, samples evaluated, 0)
// A lane's relative error is |f - r| / max(|r|, floor) against the reference column r (the
// caller's rgb per sample, padded to one vec4 texel on upload: a uniform texel buffer, the
// runner's R32G32B32A32_SFLOAT view), for finite f and r; the
// largest wins, ties to the lower index; -1 with index 0xffffffff when nothing was compared.
// Counts are of samples (a NaN in any lane, ...).
// With FACET_SWEEP_RECORDS the harness writes the generated records instead (the tests'
// comparison with the CPU's stream): out_stride floats (a multiple of 4) per sample.
{{MODE}}layout(local_size_x = 64) in;

layout(set = 0, binding = 0) uniform samplerBuffer facet_ref;
layout(std430, set = 0, binding = 1) writeonly buffer FacetOut { uvec4 facet_out[]; };
layout(push_constant) uniform FacetPush {
    uint count;           // samples in this chunk
    uint first;           // the sweep index of the chunk's first sample
    uint seed_lo;
    uint seed_hi;
    uint per_invocation;  // samples per invocation
    uint has_reference;   // 0: no reference column bound; no error is computed
    float floor;          // the relative error's absolute floor
    uint out_stride;      // records mode: floats per record
} facet_push;

{{PRELUDE}}
{{STREAM}}
{{FUNCTION}}
// The record of sweep sample `index`, in the record layout of {{NAME}}.
void facet_sweep_record(uint index, out float facet_rec[{{RECORD_FLOATS}}]) {
    uint key = facet_sweep_key(index, facet_push.seed_lo, facet_push.seed_hi);
    vec3 l = facet_sweep_direction(key, 0u);
    vec3 v = facet_sweep_direction(key, 2u);
    for (int k = 0; k < {{RECORD_FLOATS}}; ++k) facet_rec[k] = 0.0;
    facet_rec[2] = 1.0;
    facet_rec[3] = l.x;
    facet_rec[4] = l.y;
    facet_rec[5] = l.z;
    facet_rec[6] = v.x;
    facet_rec[7] = v.y;
    facet_rec[8] = v.z;
    facet_rec[9] = 1.0;
{{SWEEP_PARAMS}}}

#ifdef FACET_SWEEP_RECORDS
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= facet_push.count) return;
    float facet_rec[{{RECORD_FLOATS}}];
    facet_sweep_record(facet_push.first + i, facet_rec);
    uint b = i * (facet_push.out_stride / 4u);
    for (uint k = 0u; k < {{RECORD_FLOATS}}u / 4u; ++k)
        facet_out[b + k] = floatBitsToUint(vec4(facet_rec[4u * k], facet_rec[4u * k + 1u],
                                                facet_rec[4u * k + 2u], facet_rec[4u * k + 3u]));
}
#else
const float facet_sweep_float_max = 3.40282347e38;  // the largest float: |x| <= it for finite x alone
float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }

shared float facet_s_err[64];
shared uint facet_s_index[64];
shared uint facet_s_nan[64];
shared uint facet_s_inf[64];
shared uint facet_s_neg[64];
shared float facet_s_max[64];
shared uint facet_s_count[64];

void main() {
    uint lid = gl_LocalInvocationID.x;
    float err = -1.0;
    uint worst = 0xffffffffu;
    uint nans = 0u, infs = 0u, negs = 0u, evaluated = 0u;
    float largest = 0.0;
    uint base = gl_WorkGroupID.x * 64u * facet_push.per_invocation + lid;
    for (uint j = 0u; j < facet_push.per_invocation; ++j) {
        uint s = base + j * 64u;
        if (s >= facet_push.count) break;
        uint index = facet_push.first + s;
        float facet_rec[{{RECORD_FLOATS}}];
        facet_sweep_record(index, facet_rec);
{{LOAD_RECORD}}        FacetGeometry g;
{{LOAD_GEOMETRY}}{{LOAD_PARAMS}}        vec3 f = {{CALL}};
        ++evaluated;
        if (any(isnan(f))) ++nans;
        if (any(isinf(f))) ++infs;
        if (any(lessThan(f, vec3(0.0)))) ++negs;
        bvec3 finite_f = lessThanEqual(abs(f), vec3(facet_sweep_float_max));
        largest = max(largest, max3(mix(vec3(0.0), abs(f), finite_f)));
        if (facet_push.has_reference != 0u) {  // a branch: no load past a 16-byte dummy buffer
            vec3 r = texelFetch(facet_ref, int(s)).xyz;
            precise vec3 e = abs(f - r) / max(abs(r), vec3(facet_push.floor));
            // Lanes with a non-finite f or r, or an error of 0 / 0, are left out (as -1).
            vec3 kept = mix(vec3(-1.0), e, greaterThanEqual(e, vec3(0.0)));
            kept = mix(vec3(-1.0), kept, finite_f);
            kept = mix(vec3(-1.0), kept, lessThanEqual(abs(r), vec3(facet_sweep_float_max)));
            float worst_lane = max3(kept);  // selects and maxima: exact
            if (worst_lane > err) {
                err = worst_lane;
                worst = index;
            }
        }
    }
    facet_s_err[lid] = err;
    facet_s_index[lid] = worst;
    facet_s_nan[lid] = nans;
    facet_s_inf[lid] = infs;
    facet_s_neg[lid] = negs;
    facet_s_max[lid] = largest;
    facet_s_count[lid] = evaluated;
    barrier();
    for (uint w = 32u; w > 0u; w >>= 1u) {
        if (lid < w) {
            uint o = lid + w;
            float eo = facet_s_err[o];
            uint io = facet_s_index[o];
            if (eo > facet_s_err[lid] || (eo == facet_s_err[lid] && io < facet_s_index[lid])) {
                facet_s_err[lid] = eo;
                facet_s_index[lid] = io;
            }
            facet_s_nan[lid] += facet_s_nan[o];
            facet_s_inf[lid] += facet_s_inf[o];
            facet_s_neg[lid] += facet_s_neg[o];
            facet_s_max[lid] = max(facet_s_max[lid], facet_s_max[o]);
            facet_s_count[lid] += facet_s_count[o];
        }
        barrier();
    }
    if (lid == 0u) {
        facet_out[2u * gl_WorkGroupID.x] = uvec4(floatBitsToUint(facet_s_err[0]),
                                                 facet_s_index[0], facet_s_nan[0],
                                                 facet_s_inf[0]);
        facet_out[2u * gl_WorkGroupID.x + 1u] = uvec4(
            facet_s_neg[0], floatBitsToUint(facet_s_max[0]), facet_s_count[0], 0u);
    }
}
#endif
