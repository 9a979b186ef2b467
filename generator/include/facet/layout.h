// The sample record: the one layout that every emitter, runner, sampler, CSV reader and the lab
// read. A record is N.xyz L.xyz V.xyz T.xyz (12 floats), then each parameter's lanes in
// declared order (an rgb parameter has three, a float or bool one). Bools are stored as 0 / 1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facet/ir.h"

namespace facet {

struct RecordLayout {
    static constexpr uint32_t kN = 0, kL = 3, kV = 6, kT = 9;
    static constexpr uint32_t kGeometry = kGeomFloats;  // the geometry floats before parameters

    // The parameters themselves are described once, by IrParam (facet/ir.h): name, type, range,
    // default, doc. The layout only places them.
    std::vector<uint32_t> offset;  // per parameter: the record index of its first lane
    uint32_t floats = kGeometry;   // floats per record
    bool reads_tangent = false;    // whether the function reads T (an anisotropic model)

    RecordLayout() = default;
    RecordLayout(const std::vector<IrParam>& params, bool reads_tangent);
    /// The layout of a function's records: its parameters, and whether it reads T.
    static RecordLayout of(const Function& fn);

    /// Floats per record where a device reads it as whole vec4s (the Vulkan runner and the
    /// compute harness of emit_glsl): `floats` rounded up to a multiple of 4, the padding after
    /// the last lane. The host's records (samples, CPU, judge) are `floats` long, unpadded.
    static constexpr uint32_t deviceFloats(uint32_t floats) { return (floats + 3) / 4 * 4; }

    /// The device's record of this layout (the compute harness, the Vulkan runner): the host's
    /// without T where the function does not read it, padded (deviceFloats). lavapipe's
    /// dispatch is bound by the bytes it reads: `standard`'s record is 14 floats in 16 on the
    /// device, where 17 in 20 read 25 % more (bench/vulkan_bench.cpp).
    uint32_t deviceGapFloats() const { return reads_tangent ? 0 : 3; }  // at kT
    uint32_t deviceRecordFloats() const { return deviceFloats(floats - deviceGapFloats()); }
    /// Host float k's index in the device record (k not one of T's left-out floats).
    uint32_t deviceLane(uint32_t k) const { return k < kT ? k : k - deviceGapFloats(); }
    /// The host float at device index d, or `floats` or more for the padding.
    uint32_t hostLane(uint32_t d) const { return d < kT ? d : d + deviceGapFloats(); }

    /// The record index of a Param node's `index` (parameter * 3 + lane).
    uint32_t paramLane(uint32_t node_index) const {
        return offset[node_index / 3] + node_index % 3;
    }
    /// Column names, in record order: n.x ... t.z, then `name` or name.r, name.g, name.b.
    static std::vector<std::string> columns(const std::vector<IrParam>& params);
};

}  // namespace facet
