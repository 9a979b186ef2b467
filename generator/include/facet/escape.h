// Text for XML, SVG and HTML: the one escape every writer of markup uses.
#pragma once

#include <string>

namespace facet {

/// `s` with &, <, > and " replaced by their entities (safe in element text and in attributes).
inline std::string xmlEscape(const std::string& s) {
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else if (c == '"')
            o += "&quot;";
        else
            o += c;
    }
    return o;
}

}  // namespace facet
