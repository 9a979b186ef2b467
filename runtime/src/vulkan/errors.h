// Error reporting shared by the Vulkan runner's files: every call may pass a null error.
#pragma once

#include <string>
#include <utility>

namespace facet::rt {

inline void setError(std::string* error, std::string text) {
    if (error) *error = std::move(text);
}

}  // namespace facet::rt
