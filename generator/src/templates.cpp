// Access to the files of templates/ embedded at build time (cmake/Embed.cmake).
#include <stdexcept>

#include "emit_common.h"
#include "facet/program.h"

namespace facet {

const std::vector<std::pair<std::string, std::string>>& embeddedFiles();

const std::string& templateText(const std::string& name) {
    for (const auto& [path, text] : embeddedFiles())
        if (path == name) return text;
    throw std::logic_error("facet was built without templates/" + name);
}

const std::vector<std::pair<std::string, std::string>>& stdlibSources() {
    static const std::vector<std::pair<std::string, std::string>> files = [] {
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto& [path, text] : embeddedFiles())
            if (path.compare(0, 6, "terms/") == 0) out.push_back({path.substr(6), text});
        return out;
    }();
    return files;
}

}  // namespace facet
