// Instance creation (loader, validation layer, debug messenger) and device enumeration.
#pragma once

#include <string>
#include <vector>

#include "context_impl.h"

namespace facet::rt {

// Opens the loader and creates context->instance (and, with context->options.validation, the
// validation layer and a messenger feeding context->messages).
bool createInstance(VulkanContext::Impl* context, std::string* error);

// The physical devices of context->instance and their descriptions, in loader order. False
// with a message when there are none.
bool enumerateDevices(const VulkanContext::Impl& context, std::vector<VkPhysicalDevice>* handles,
                      std::vector<DeviceInfo>* infos, std::string* error);

}  // namespace facet::rt
