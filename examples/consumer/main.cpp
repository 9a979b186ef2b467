// Calls the generated model two ways (one sample, and a batch of structure-of-arrays columns)
// and checks they agree bit for bit; embeds the generated SPIR-V and checks its header. Exit 0
// when all is well.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "paint.h"        // generated: facet::f32::model_paint, material_red_paint, *_batch
#include "paint_spirv.h"  // generated: facet_spirv_<shader>[] as SPIR-V words

int main() {
    // Light and view 30 degrees either side of the normal, in the plane of incidence.
    const float s = 0.5f, c = std::sqrt(3.0f) / 2.0f;
    facet::Geometry g{{0, 0, 1}, {s, 0, c}, {-s, 0, c}, {1, 0, 0}};
    const glm::vec3 one = facet::f32::material_red_paint(g);

    const float Nx = 0, Ny = 0, Nz = 1, Lx = s, Ly = 0, Lz = c, Vx = -s, Vy = 0, Vz = c;
    const float Tx = 1, Ty = 0, Tz = 0;
    float r, gr, b;
    facet::f32::material_red_paint_batch(1, &Nx, &Ny, &Nz, &Lx, &Ly, &Lz, &Vx, &Vy, &Vz, &Tx, &Ty,
                                         &Tz, &r, &gr, &b);
    std::printf("red_paint at 30/30 degrees: %.9g %.9g %.9g\n", one.x, one.y, one.z);
    if (std::memcmp(&r, &one.x, 4) != 0 || std::memcmp(&gr, &one.y, 4) != 0 ||
        std::memcmp(&b, &one.z, 4) != 0) {
        std::printf("the batch and the scalar form disagree\n");
        return 1;
    }
    // Lambert alone is albedo / pi; the coat adds a positive specular term.
    if (!(one.x > 0.6f / 3.14159265f && one.y > 0.05f / 3.14159265f)) return 1;

    const std::uint32_t magic = 0x07230203u;  // SPIR-V spec, 3.1 "Magic Number"
    if (facet_spirv_red_paint_comp[0] != magic || sizeof facet_spirv_paint_frag < 64) {
        std::printf("the embedded SPIR-V is not SPIR-V\n");
        return 1;
    }
    std::printf("embedded SPIR-V: red_paint.comp %zu words\n",
                sizeof facet_spirv_red_paint_comp / sizeof(std::uint32_t));
    return 0;
}
