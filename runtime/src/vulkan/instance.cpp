// Instance creation and device enumeration.
#include "instance.h"

#include <algorithm>
#include <cstring>

#include "errors.h"

namespace facet::rt {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

const char* severityName(VkDebugUtilsMessageSeverityFlagBitsEXT severity) {
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) return "ERROR";
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return "WARNING";
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT) return "INFO";
    return "VERBOSE";
}

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT,
                                         const VkDebugUtilsMessengerCallbackDataEXT* data,
                                         void* user) {
    std::string text = std::string("[") + severityName(severity) + "] ";
    if (data && data->pMessageIdName) text += std::string(data->pMessageIdName) + ": ";
    if (data && data->pMessage) text += data->pMessage;
    static_cast<VulkanContext::Impl*>(user)->addMessage(std::move(text));
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(VulkanContext::Impl* context) {
    VkDebugUtilsMessengerCreateInfoEXT info{};
    info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = onMessage;
    info.pUserData = context;
    return info;
}

bool hasValidationLayer(const vk::Functions& fn) {
    uint32_t count = 0;
    if (fn.vkEnumerateInstanceLayerProperties(&count, nullptr) != VK_SUCCESS) return false;
    std::vector<VkLayerProperties> layers(count);
    if (fn.vkEnumerateInstanceLayerProperties(&count, layers.data()) < 0) return false;
    layers.resize(count);
    return std::any_of(layers.begin(), layers.end(), [](const VkLayerProperties& layer) {
        return std::strcmp(layer.layerName, kValidationLayer) == 0;
    });
}

std::string versionText(uint32_t version) {
    return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
           std::to_string(VK_API_VERSION_MINOR(version)) + "." +
           std::to_string(VK_API_VERSION_PATCH(version));
}

const char* typeName(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "cpu";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual";
        default:
            return "other";
    }
}

DeviceInfo describe(const VulkanContext::Impl& context, VkPhysicalDevice device, uint32_t index) {
    VkPhysicalDeviceProperties properties{};
    context.fn.vkGetPhysicalDeviceProperties(device, &properties);
    DeviceInfo info;
    info.index = index;
    info.name = properties.deviceName;
    info.type = typeName(properties.deviceType);
    info.api_version = versionText(properties.apiVersion);
    if (properties.apiVersion >= VK_API_VERSION_1_2) {  // VkPhysicalDeviceDriverProperties
        VkPhysicalDeviceDriverProperties driver{};
        driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
        VkPhysicalDeviceProperties2 properties2{};
        properties2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
        properties2.pNext = &driver;
        context.fn.vkGetPhysicalDeviceProperties2(device, &properties2);
        info.driver = std::string(driver.driverName) + " (" + driver.driverInfo + ")";
    }
    return info;
}

}  // namespace

void VulkanContext::Impl::addMessage(std::string text) {
    std::lock_guard<std::mutex> lock(messages_mutex);
    messages.push_back(std::move(text));
}

bool createInstance(VulkanContext::Impl* context, std::string* error) {
    vk::Functions& fn = context->fn;
    if (!vk::loadGlobal(context->options.loader, &fn, error)) return false;
    uint32_t loader_version = 0;
    if (fn.vkEnumerateInstanceVersion(&loader_version) != VK_SUCCESS ||
        loader_version < VK_API_VERSION_1_1) {
        setError(error, "the Vulkan loader supports only Vulkan " + versionText(loader_version) +
                            "; facet needs 1.1");
        return false;
    }
    const bool validation = context->options.validation;
    if (validation && !hasValidationLayer(fn)) {
        setError(error, std::string("validation requested but ") + kValidationLayer +
                            " is not installed (Debian: vulkan-validationlayers)");
        return false;
    }

    VkApplicationInfo application{};
    application.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    application.pApplicationName = "facet";
    application.pEngineName = "facet";
    application.apiVersion = std::min<uint32_t>(loader_version, VK_API_VERSION_1_3);

    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    VkDebugUtilsMessengerCreateInfoEXT messenger = messengerInfo(context);
    const VkValidationFeatureEnableEXT enables[] = {
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{};
    features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    VkInstanceCreateInfo create{};
    create.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    create.pApplicationInfo = &application;
    if (validation) {
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        // Chained, the messenger also sees vkCreateInstance and vkDestroyInstance.
        features.pNext = &messenger;
        create.pNext = &features;
    }
    create.enabledLayerCount = static_cast<uint32_t>(layers.size());
    create.ppEnabledLayerNames = layers.data();
    create.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    create.ppEnabledExtensionNames = extensions.data();

    const VkResult result = fn.vkCreateInstance(&create, nullptr, &context->instance);
    if (result != VK_SUCCESS) context->instance = VK_NULL_HANDLE;
    if (result == VK_ERROR_INCOMPATIBLE_DRIVER) {
        setError(error,
                 "no Vulkan driver found (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER); "
                 "install one (Debian: mesa-vulkan-drivers for lavapipe) and check "
                 "VK_ICD_FILENAMES / VK_DRIVER_FILES");
        return false;
    }
    if (result != VK_SUCCESS) {
        setError(error, vkFailure("vkCreateInstance", result));
        return false;
    }
    if (!vk::loadInstance(&fn, context->instance, validation, error)) return false;
    if (validation) {
        const VkResult made = fn.vkCreateDebugUtilsMessengerEXT(context->instance, &messenger,
                                                                nullptr, &context->messenger);
        if (made != VK_SUCCESS) {
            context->messenger = VK_NULL_HANDLE;
            setError(error, vkFailure("vkCreateDebugUtilsMessengerEXT", made));
            return false;
        }
    }
    return true;
}

bool enumerateDevices(const VulkanContext::Impl& context, std::vector<VkPhysicalDevice>* handles,
                      std::vector<DeviceInfo>* infos, std::string* error) {
    uint32_t count = 0;
    VkResult result = context.fn.vkEnumeratePhysicalDevices(context.instance, &count, nullptr);
    if (result == VK_SUCCESS && count > 0) {
        handles->resize(count);
        result = context.fn.vkEnumeratePhysicalDevices(context.instance, &count, handles->data());
        handles->resize(count);
    }
    if (result < 0) {
        setError(error, vkFailure("vkEnumeratePhysicalDevices", result));
        return false;
    }
    if (count == 0) {
        setError(error,
                 "no Vulkan devices found; install a driver (Debian: mesa-vulkan-drivers for "
                 "lavapipe) and check VK_ICD_FILENAMES / VK_DRIVER_FILES");
        return false;
    }
    infos->clear();
    for (uint32_t i = 0; i < count; ++i) infos->push_back(describe(context, (*handles)[i], i));
    return true;
}

std::string vkFailure(const char* what, VkResult result) {
    return std::string(what) + " failed: " + vk::resultName(result);
}

bool VulkanContext::listDevices(std::vector<DeviceInfo>* devices, std::string* error) {
    VulkanContext::Impl context;
    std::vector<VkPhysicalDevice> handles;
    return createInstance(&context, error) && enumerateDevices(context, &handles, devices, error);
}

}  // namespace facet::rt
