#version 450
// facet fragment harness for {{NAME}}: shades a sphere lit by one directional light, viewed
// from +z. The vertex stage draws a quad with facet_uv in [-1, 1]^2 over the sphere's square.
layout(location = 0) in vec2 facet_uv;
layout(location = 0) out vec4 facet_color;

layout(std140, set = 0, binding = 0) uniform FacetScene {
    vec4 light_dir;    // toward the light, unit length
    vec4 light_color;  // irradiance at normal incidence, rgb
    vec4 params[{{PARAM_SLOTS}}];  // each parameter in its own slot (.x for float and bool)
} facet_scene;

{{PRELUDE}}
{{FUNCTION}}
void main() {
    float r2 = dot(facet_uv, facet_uv);
    if (r2 > 1.0) discard;
    FacetGeometry g;
    g.N = vec3(facet_uv, sqrt(1.0 - r2));
    g.L = facet_scene.light_dir.xyz;
    g.V = vec3(0.0, 0.0, 1.0);
    // Strands run around the vertical axis (brushed along latitude).
    vec3 t = vec3(g.N.z, 0.0, -g.N.x);
    float tl = length(t);
    g.T = tl > 0.0 ? t / tl : vec3(1.0, 0.0, 0.0);
{{LOAD_PARAMS}}    vec3 f = {{CALL}};
    float nol = facet_max(dot(g.N, g.L), 0.0);
    facet_color = vec4(f * nol * facet_scene.light_color.rgb, 1.0);
}
