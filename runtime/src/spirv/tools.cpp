// SPIR-V utilities: instruction count, validation, disassembly, C++ header text.
#include <cstdio>
#include <spirv-tools/libspirv.hpp>

#include "facet/runtime/spirv.h"

namespace facet::rt {
namespace {

constexpr spv_target_env kTargetEnv = SPV_ENV_VULKAN_1_1;
constexpr size_t kHeaderWords = 5;

}  // namespace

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

bool validateSpirv(const std::vector<uint32_t>& words, std::string* error) {
    spvtools::SpirvTools tools(kTargetEnv);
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
    spvtools::SpirvTools tools(kTargetEnv);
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
