// Numbers as text: the one printf-style %g that reports, messages and emitted comments use.
#pragma once

#include <cstdio>
#include <string>

namespace facet {

/// `v` with `digits` significant digits, as printf's "%.*g" writes it ("0.00123", "1.5e+09",
/// "inf", "nan").
inline std::string sigDigits(double v, int digits) {
    char b[48];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

}  // namespace facet
