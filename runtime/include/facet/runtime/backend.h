// The backends a model runs on, and their names: the one place that spells them.
//
// A backend is a value of Backend, a row of kBackends (its name on the command line and in
// reports, its short label for tables, whether it evaluates in float) and a runner registered in
// runtime/src/check/check.cpp (with its transcendental error table, for float backends).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace facet::rt {

enum class Backend : uint8_t {
    Vulkan,     // the GLSL compute shader on a Vulkan device (lavapipe by default)
    Cpu,        // the emitted C++ float variant
    Reference,  // the emitted C++ double variant: what the float backends are judged against
};

struct BackendInfo {
    Backend id;
    const char* name;   // "vulkan": --backend, JSON keys ("vulkan_cpu"), messages
    const char* label;  // "vk": the table's column headers ("vk-cpu ulp")
    bool is_float;      // false for the reference
};

/// In Backend order.
inline constexpr BackendInfo kBackends[] = {
    {Backend::Vulkan, "vulkan", "vk", true},
    {Backend::Cpu, "cpu", "cpu", true},
    {Backend::Reference, "reference", "ref", false},
};
inline constexpr size_t kBackendCount = sizeof kBackends / sizeof kBackends[0];

inline const BackendInfo& backendInfo(Backend b) {
    return kBackends[static_cast<size_t>(b)];
}
inline const char* backendName(Backend b) {
    return backendInfo(b).name;
}

/// The backend called `name`; false if there is none.
inline bool parseBackend(const std::string& name, Backend* out) {
    for (const BackendInfo& b : kBackends)
        if (name == b.name) return *out = b.id, true;
    return false;
}

/// "vulkan, cpu or reference": for usage and error messages.
inline std::string backendNameList() {
    std::string s;
    for (size_t i = 0; i < kBackendCount; ++i)
        s += std::string(i == 0 ? "" : i + 1 == kBackendCount ? " or " : ", ") + kBackends[i].name;
    return s;
}

}  // namespace facet::rt
