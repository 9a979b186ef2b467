// SPIR-V utilities: instruction count, validation, disassembly, C++ header text.
#include <cstdio>
#include <spirv-tools/libspirv.hpp>

#include "facet/runtime/spirv.h"
#include "spirv_env.h"

namespace facet::rt {
namespace {

constexpr size_t kHeaderWords = 5;

}  // namespace

spv_target_env toolsEnv(SpirvEnv env) {
    switch (env) {
        case SpirvEnv::Vulkan1_0:
            return SPV_ENV_VULKAN_1_0;
        case SpirvEnv::Vulkan1_1:
            return SPV_ENV_VULKAN_1_1;
        case SpirvEnv::Vulkan1_2:
            return SPV_ENV_VULKAN_1_2;
        case SpirvEnv::Vulkan1_3:
            return SPV_ENV_VULKAN_1_3;
    }
    return SPV_ENV_VULKAN_1_1;
}

const char* spirvEnvName(SpirvEnv env) {
    switch (env) {
        case SpirvEnv::Vulkan1_0:
            return "vulkan1.0";
        case SpirvEnv::Vulkan1_1:
            return "vulkan1.1";
        case SpirvEnv::Vulkan1_2:
            return "vulkan1.2";
        case SpirvEnv::Vulkan1_3:
            return "vulkan1.3";
    }
    return "?";
}

bool parseSpirvEnv(const std::string& name, SpirvEnv* out) {
    for (SpirvEnv e :
         {SpirvEnv::Vulkan1_0, SpirvEnv::Vulkan1_1, SpirvEnv::Vulkan1_2, SpirvEnv::Vulkan1_3})
        if (name == spirvEnvName(e)) return *out = e, true;
    return false;
}

size_t countInstructions(const std::vector<uint32_t>& words) {
    size_t count = 0;
    size_t at = kHeaderWords;
    while (at < words.size()) {
        const uint32_t length = words[at] >> 16;
        if (length == 0) break;  // malformed; what was counted so far stands
        at += length;
        ++count;
    }
    return count;
}

bool validateSpirv(const std::vector<uint32_t>& words, std::string* error, SpirvEnv env) {
    spvtools::SpirvTools tools(toolsEnv(env));
    std::string messages;
    tools.SetMessageConsumer([&messages](spv_message_level_t, const char*,
                                         const spv_position_t& position, const char* message) {
        messages += "spirv-val: ";
        messages += message;
        messages += " (word " + std::to_string(position.index) + ")\n";
    });
    if (tools.Validate(words)) return true;
    if (error) *error = messages.empty() ? std::string("spirv-val: invalid module") : messages;
    return false;
}

std::string disassemble(const std::vector<uint32_t>& words) {
    spvtools::SpirvTools tools(toolsEnv(kDefaultSpirvEnv));
    std::string messages;
    tools.SetMessageConsumer(
        [&messages](spv_message_level_t, const char*, const spv_position_t&, const char* message) {
            messages += std::string(message) + "\n";
        });
    std::string text;
    const uint32_t options =
        SPV_BINARY_TO_TEXT_OPTION_FRIENDLY_NAMES | SPV_BINARY_TO_TEXT_OPTION_INDENT;
    if (!tools.Disassemble(words, &text, options)) return "disassembly failed: " + messages;
    return text;
}

std::string spirvArray(const std::string& symbol, const std::vector<uint32_t>& words) {
    constexpr size_t kPerLine = 8;
    std::string text = "inline constexpr std::uint32_t " + symbol + "[] = {";
    char word[16];
    for (size_t i = 0; i < words.size(); ++i) {
        text += i % kPerLine == 0 ? "\n    " : " ";
        std::snprintf(word, sizeof word, "0x%08xu,", static_cast<unsigned>(words[i]));
        text += word;
    }
    return text + "\n};\n";
}

std::string spirvHeader(const std::string& symbol, const std::vector<uint32_t>& words) {
    return "// SPIR-V module, " + std::to_string(words.size()) +
           " words. Generated; do not edit.\n#pragma once\n\n#include <cstdint>\n\n" +
           spirvArray(symbol, words);
}

}  // namespace facet::rt
