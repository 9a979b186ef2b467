// Sample and result CSV files: parsing with positioned errors, and formatting.
#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>

#include "facet/runtime/samples.h"

namespace facet::rt {
namespace {

struct Cell {
    std::string_view text;  // without the spaces and tabs around it
    size_t col = 1;         // 1-based column of the text (of the cell start when empty)
};

struct Line {
    size_t number = 0;      // 1-based
    std::string_view text;  // without the line end
};

// A UTF-8 byte order mark at the start is not part of the text (columns count from after it).
std::string_view withoutBom(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    return text;
}

// A bound or a length for a message: the shortest form that reads back the same.
std::string shortNumber(double v) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, r.ptr);
}

bool isBlank(std::string_view s) {
    return s.find_first_not_of(" \t") == std::string_view::npos;
}

// Lines up to the last non-blank one; "\r\n" and "\n" end lines.
std::vector<Line> splitLines(std::string_view text) {
    std::vector<Line> lines;
    size_t pos = 0, number = 1, last = 0;
    while (pos < text.size()) {
        size_t end = text.find('\n', pos);
        const size_t next = end == std::string_view::npos ? text.size() : end + 1;
        if (end == std::string_view::npos) end = text.size();
        if (end > pos && text[end - 1] == '\r') --end;
        lines.push_back({number++, text.substr(pos, end - pos)});
        if (!isBlank(lines.back().text)) last = lines.size();
        pos = next;
    }
    lines.resize(last);
    return lines;
}

std::vector<Cell> splitCells(std::string_view line) {
    std::vector<Cell> cells;
    size_t start = 0;
    while (true) {
        size_t end = line.find(',', start);
        if (end == std::string_view::npos) end = line.size();
        std::string_view raw = line.substr(start, end - start);
        const size_t lead = raw.find_first_not_of(" \t");
        Cell cell;
        if (lead == std::string_view::npos) {
            cell.col = start + 1;
        } else {
            const size_t trail = raw.find_last_not_of(" \t");
            cell.text = raw.substr(lead, trail - lead + 1);
            cell.col = start + lead + 1;
        }
        cells.push_back(cell);
        if (end == line.size()) break;
        start = end + 1;
    }
    return cells;
}

std::string quoted(std::string_view s) {
    if (s.empty()) return "an empty cell";
    std::string q = "'";
    q += s.size() > 40 ? std::string(s.substr(0, 40)) + "..." : std::string(s);
    return q + "'";
}

bool fail(std::string* error, const std::string& path, size_t line, size_t col,
          const std::string& what) {
    if (error) {
        *error = path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": error: " + what;
    }
    return false;
}

// Exact decimal (or inf/nan) to double, like strtod but locale-independent; a leading '+' is
// allowed. Out of double's range: +-inf on overflow, +-0 on underflow; *range (if given) is
// then +1 or -1, else 0.
bool parseNumber(std::string_view s, double* value, int* range = nullptr) {
    if (range) *range = 0;
    if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
    const char* end = s.data() + s.size();
    const auto result = std::from_chars(s.data(), end, *value, std::chars_format::general);
    if (result.ptr != end || s.empty()) return false;
    if (result.ec == std::errc()) return true;
    if (result.ec != std::errc::result_out_of_range) return false;
    // Decimal exponent of the leading digit: > 0 overflows, else underflows.
    const bool negative = s[0] == '-';
    long long lead = 0, exp10 = 0;
    bool seen_point = false, seen_digit = false;
    size_t i = negative ? 1 : 0;
    for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
        if (s[i] == '.') {
            seen_point = true;
        } else if (!seen_digit && s[i] == '0') {
            if (seen_point) --lead;
        } else if (!seen_digit) {
            seen_digit = true;
            if (seen_point) --lead;
        } else if (!seen_point) {
            ++lead;
        }
    }
    const bool exp_negative = i + 1 < s.size() && s[i + 1] == '-';
    for (size_t k = i + 1; k < s.size(); ++k) {
        if (s[k] >= '0' && s[k] <= '9' && exp10 < 100000000) exp10 = exp10 * 10 + (s[k] - '0');
    }
    if (!seen_digit) {  // a zero with a huge exponent: zero
        *value = negative ? -0.0 : 0.0;
        return true;
    }
    const bool overflow = lead + (exp_negative ? -exp10 : exp10) > 0;
    const double magnitude = overflow ? HUGE_VAL : 0.0;
    *value = negative ? -magnitude : magnitude;
    if (range) *range = overflow ? 1 : -1;
    return true;
}

void appendNumber(std::string* out, double value, int digits, bool as_float) {
    if (std::isnan(value)) {
        *out += "nan";
        return;
    }
    if (std::isinf(value)) {
        *out += value < 0 ? "-inf" : "inf";
        return;
    }
    char buffer[64];
    const auto result =
        as_float ? std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(value),
                                 std::chars_format::general, digits)
                 : std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general,
                                 digits);
    out->append(buffer, result.ptr);
}

// A column name's place: a record offset, or -1 for a result column (ignored).
struct Known {
    int offset = -1;
    size_t param = 0;  // the parameter, for offset >= RecordLayout::kGeometry
};

struct Group {
    std::vector<std::string> names;
};

// Any unit vector perpendicular to n (deterministic), from the float n.
void perpendicular(const float* n, float* t) {
    double x = n[0], y = n[1], z = n[2];
    const double len = std::sqrt(x * x + y * y + z * z);
    t[0] = 1, t[1] = 0, t[2] = 0;
    if (!(len > 0) || !std::isfinite(len)) return;
    x /= len, y /= len, z /= len;
    const double ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
    double a[3] = {0, 0, 0};
    a[ax <= ay && ax <= az ? 0 : ay <= az ? 1 : 2] = 1;
    const double d = a[0] * x + a[1] * y + a[2] * z;
    const double p[3] = {a[0] - d * x, a[1] - d * y, a[2] - d * z};
    const double pl = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int k = 0; k < 3; ++k) t[k] = static_cast<float>(p[k] / pl);
}

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i > 0) s += i + 1 == names.size() ? " and " : ", ";
        s += names[i];
    }
    return s;
}

}  // namespace

bool parseSamplesCsv(const std::string& path, const std::string& text,
                     const std::vector<ParamSpec>& params, bool needs_tangent, SampleSet* out,
                     std::string* error, const CsvOptions& options,
                     std::vector<std::string>* warnings) {
    const std::vector<Line> lines = splitLines(withoutBom(text));
    if (lines.empty()) {
        return fail(error, path, 1, 1,
                    "expected a header row of column names, found an empty file");
    }
    if (isBlank(lines[0].text)) {
        return fail(error, path, 1, 1,
                    "expected a header row of column names, found an empty line");
    }

    SampleSet set;
    set.columns = sampleColumns(params);
    set.stride = static_cast<uint32_t>(set.columns.size());
    std::map<std::string, Known, std::less<>> known;
    std::vector<Group> groups = {{{"t.x", "t.y", "t.z"}}};
    for (int k = 0; k < static_cast<int>(RecordLayout::kGeometry); ++k)
        known[set.columns[k]] = {k, 0};
    std::map<std::string, size_t, std::less<>> rgb_names;  // base name of an rgb parameter
    int offset = RecordLayout::kGeometry;
    for (size_t q = 0; q < params.size(); ++q) {
        const ParamSpec& p = params[q];
        if (p.type == Type::Rgb) {
            groups.push_back({{p.name + ".r", p.name + ".g", p.name + ".b"}});
            for (const std::string& name : groups.back().names) {
                known[name] = {offset++, q};
            }
            rgb_names[p.name] = q;
        } else {
            known[p.name] = {offset++, q};
        }
    }
    for (const char* name : {"f.r", "f.g", "f.b"}) known[name] = {-1, 0};

    // Header: column index -> Known; where each known column was first seen.
    const std::vector<Cell> header = splitCells(lines[0].text);
    std::vector<Known> columns;
    std::vector<std::string_view> column_names;
    std::map<std::string, size_t, std::less<>> seen;  // name -> column position
    for (const Cell& cell : header) {
        if (cell.text.empty()) {
            return fail(error, path, 1, cell.col, "expected a column name, found an empty cell");
        }
        const auto it = known.find(cell.text);
        if (it == known.end()) {
            std::string what = "expected a column name (n.x ... v.z, t.x t.y t.z, f.r f.g f.b";
            for (const ParamSpec& p : params) {
                what += ", " + (p.type == Type::Rgb ? p.name + ".r/g/b" : p.name);
            }
            what += "), found " + quoted(cell.text);
            if (rgb_names.count(cell.text)) {
                what += " (an rgb parameter is given as " + std::string(cell.text) + ".r, " +
                        std::string(cell.text) + ".g and " + std::string(cell.text) + ".b)";
            }
            return fail(error, path, 1, cell.col, what);
        }
        const auto [prev, inserted] = seen.emplace(std::string(cell.text), cell.col);
        if (!inserted) {
            return fail(error, path, 1, cell.col,
                        "expected each column once, found " + quoted(cell.text) +
                            " again (first at column " + std::to_string(prev->second) + ")");
        }
        columns.push_back(it->second);
        column_names.push_back(cell.text);
    }
    const size_t header_end = lines[0].text.size() + 1;
    for (int k = 0;
         k < static_cast<int>(needs_tangent ? RecordLayout::kGeometry : RecordLayout::kT); ++k) {
        if (!seen.count(set.columns[k])) {
            return fail(error, path, 1, header_end,
                        "expected a column '" + set.columns[k] + "'" +
                            (k >= 9 ? " (the model needs a tangent)" : "") +
                            ", found none in the header");
        }
    }
    for (const Group& g : groups) {
        std::vector<std::string> present;
        size_t col = 0;
        for (const std::string& name : g.names) {
            const auto it = seen.find(name);
            if (it == seen.end()) continue;
            present.push_back(name);
            if (col == 0 || it->second < col) col = it->second;
        }
        if (!present.empty() && present.size() < g.names.size()) {
            return fail(
                error, path, 1, col,
                "expected all of " + joined(g.names) + " or none, found only " + joined(present));
        }
    }
    const bool has_tangent = seen.count("t.x") > 0;

    // Defaults of a record.
    std::vector<float> defaults(set.stride, 0.0f);
    offset = RecordLayout::kGeometry;
    for (const ParamSpec& p : params) {
        for (uint32_t lane = 0; lane < p.lanes(); ++lane) {
            defaults[offset++] = static_cast<float>(p.default_value[lane]);
        }
    }

    if (lines.size() == 1) {
        return fail(error, path, lines[0].number + 1, 1,
                    "expected a row of sample values after the header, found none");
    }
    // The record offset of each vector's first component -> the column of its x cell.
    std::vector<size_t> column_of(set.stride, SIZE_MAX);
    for (size_t c = 0; c < columns.size(); ++c)
        if (columns[c].offset >= 0) column_of[columns[c].offset] = c;
    size_t renormalized = 0;
    std::string first_renormalized;

    set.data.reserve((lines.size() - 1) * set.stride);
    for (size_t r = 1; r < lines.size(); ++r) {
        const Line& line = lines[r];
        const std::string expected = "expected " + std::to_string(columns.size()) + " cells";
        if (isBlank(line.text)) {
            return fail(error, path, line.number, 1, expected + ", found an empty line");
        }
        const std::vector<Cell> cells = splitCells(line.text);
        if (cells.size() != columns.size()) {
            const size_t col =
                cells.size() < columns.size() ? line.text.size() + 1 : cells[columns.size()].col;
            return fail(error, path, line.number, col,
                        expected + ", found " + std::to_string(cells.size()));
        }
        const size_t base = set.data.size();
        set.data.insert(set.data.end(), defaults.begin(), defaults.end());
        float* rec = set.data.data() + base;
        for (size_t c = 0; c < cells.size(); ++c) {
            if (columns[c].offset < 0) continue;
            double value = 0;
            int range = 0;
            if (!parseNumber(cells[c].text, &value, &range)) {
                return fail(error, path, line.number, cells[c].col,
                            "expected a number, found " + quoted(cells[c].text));
            }
            const float rounded = static_cast<float>(value);
            const bool flushed = rounded == 0 && (value != 0 || range < 0);
            if (!options.allow_nonfinite) {
                std::string what;
                if (std::isnan(value) || (std::isinf(value) && range == 0))
                    what = "expected a finite number, found " + quoted(cells[c].text);
                else if (std::isinf(rounded))
                    what =
                        "expected a number within float's range (magnitude at most "
                        "3.40282347e38), found " +
                        quoted(cells[c].text) + ", which would become " +
                        (rounded < 0 ? "-inf" : "inf");
                else if (flushed)
                    what =
                        "expected a number within float's range (a nonzero magnitude at "
                        "least 1.4e-45), found " +
                        quoted(cells[c].text) + ", which would become 0";
                if (!what.empty()) {
                    return fail(error, path, line.number, cells[c].col,
                                what + " (--allow-nonfinite accepts NaN and infinities)");
                }
            }
            if (columns[c].offset >= static_cast<int>(RecordLayout::kGeometry)) {
                const ParamSpec& p = params[columns[c].param];
                if (p.has_range && std::isfinite(rounded) && !flushed &&
                    !(rounded >= static_cast<float>(p.lo) && rounded <= static_cast<float>(p.hi))) {
                    return fail(error, path, line.number, cells[c].col,
                                "expected " + std::string(column_names[c]) + " in [" +
                                    shortNumber(p.lo) + ", " + shortNumber(p.hi) +
                                    "] (its declared range), found " + quoted(cells[c].text));
                }
            }
            if (columns[c].offset >= static_cast<int>(RecordLayout::kGeometry) &&
                params[columns[c].param].type == Type::Bool && value != 0 && value != 1) {
                return fail(error, path, line.number, cells[c].col,
                            "expected 0 or 1 for the bool parameter '" +
                                params[columns[c].param].name + "', found " +
                                quoted(cells[c].text));
            }
            rec[columns[c].offset] = static_cast<float>(value);
        }
        for (int v = 0; v < (has_tangent ? 4 : 3); ++v) {
            float* x = rec + 3 * v;
            const Cell& cell = cells[column_of[3 * v]];
            const char* name = "n\0l\0v\0t" + 2 * v;
            if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) continue;
            const double len =
                std::sqrt(double(x[0]) * x[0] + double(x[1]) * x[1] + double(x[2]) * x[2]);
            if (len == 0) {
                return fail(error, path, line.number, cell.col,
                            std::string("expected a unit vector ") + name + " (" + name + ".x, " +
                                name + ".y, " + name + ".z), found a zero vector");
            }
            if (std::fabs(len - 1) <= kUnitTolerance) continue;
            if (!options.renormalize) {
                return fail(error, path, line.number, cell.col,
                            std::string("expected a unit vector ") + name + " (" + name + ".x, " +
                                name + ".y, " + name + ".z), found one of length " +
                                shortNumber(len) +
                                " (|length - 1| > 1e-5; --renormalize normalizes such vectors)");
            }
            for (int k = 0; k < 3; ++k) x[k] = static_cast<float>(x[k] / len);
            if (renormalized++ == 0) {
                first_renormalized = path + ":" + std::to_string(line.number) + ":" +
                                     std::to_string(cell.col) + ": warning: " + name +
                                     " has length " + shortNumber(len);
            }
        }
        if (!has_tangent) perpendicular(rec, rec + 9);
    }
    if (renormalized && warnings) {
        warnings->push_back(first_renormalized + "; renormalized it and " +
                            std::to_string(renormalized - 1) +
                            " more vectors of this file whose length differed from 1 by more "
                            "than 1e-5");
    }
    set.region.assign(set.count(), static_cast<uint8_t>(Region::User));
    *out = std::move(set);
    return true;
}

bool readSamplesCsv(const std::string& path, const std::vector<ParamSpec>& params,
                    bool needs_tangent, SampleSet* out, std::string* error,
                    const CsvOptions& options) {
    struct stat st {};
    if (stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        if (error) *error = path + ": error: cannot read the file (not a regular file)";
        return false;
    }
    if (stat(path.c_str(), &st) == 0 &&
        static_cast<unsigned long long>(st.st_size) > kMaxCsvBytes) {
        if (error)
            *error = path + ": error: the file is larger than the limit of " +
                     std::to_string(kMaxCsvBytes >> 20) + " MiB";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (error) *error = path + ": error: cannot read the file (" + std::strerror(errno) + ")";
        return false;
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        if (error) *error = path + ": error: cannot read the file";
        return false;
    }
    std::vector<std::string> warnings;
    if (!parseSamplesCsv(path, text.str(), params, needs_tangent, out, error, options, &warnings))
        return false;
    for (const std::string& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
    return true;
}

std::string formatResultsCsv(const SampleSet& in, const double* f, int digits) {
    digits = digits < 1 ? 1 : digits > 17 ? 17 : digits;
    std::string out;
    for (const std::string& name : in.columns) out += name + ",";
    out += "f.r,f.g,f.b\n";
    const size_t count = in.count();
    for (size_t i = 0; i < count; ++i) {
        const float* rec = in.record(i);
        for (uint32_t k = 0; k < in.stride; ++k) {
            appendNumber(&out, rec[k], 9, true);
            out += ',';
        }
        for (int c = 0; c < 3; ++c) {
            appendNumber(&out, f[i * 3 + c], digits, false);
            out += c < 2 ? ',' : '\n';
        }
    }
    return out;
}

bool parseResultsCsv(const std::string& path, const std::string& text, std::vector<double>* f,
                     std::string* error) {
    const std::vector<Line> lines = splitLines(withoutBom(text));
    if (lines.empty()) {
        return fail(error, path, 1, 1,
                    "expected a header row of column names, found an empty file");
    }
    const std::vector<Cell> header = splitCells(lines[0].text);
    const char* names[3] = {"f.r", "f.g", "f.b"};
    size_t at[3] = {0, 0, 0};  // 1-based column index of f.r, f.g, f.b; 0 = absent
    for (size_t c = 0; c < header.size(); ++c) {
        for (int k = 0; k < 3; ++k) {
            if (header[c].text != names[k]) continue;
            if (at[k] != 0) {
                return fail(error, path, 1, header[c].col,
                            std::string("expected each column once, found '") + names[k] +
                                "' again (first at column " +
                                std::to_string(header[at[k] - 1].col) + ")");
            }
            at[k] = c + 1;
        }
    }
    for (int k = 0; k < 3; ++k) {
        if (at[k] == 0) {
            return fail(
                error, path, 1, lines[0].text.size() + 1,
                std::string("expected a column '") + names[k] + "', found none in the header");
        }
    }
    std::vector<double> values;
    values.reserve((lines.size() - 1) * 3);
    for (size_t r = 1; r < lines.size(); ++r) {
        const Line& line = lines[r];
        const std::string expected = "expected " + std::to_string(header.size()) + " cells";
        if (isBlank(line.text)) {
            return fail(error, path, line.number, 1, expected + ", found an empty line");
        }
        const std::vector<Cell> cells = splitCells(line.text);
        if (cells.size() != header.size()) {
            const size_t col =
                cells.size() < header.size() ? line.text.size() + 1 : cells[header.size()].col;
            return fail(error, path, line.number, col,
                        expected + ", found " + std::to_string(cells.size()));
        }
        for (int k = 0; k < 3; ++k) {
            const Cell& cell = cells[at[k] - 1];
            double value = 0;
            if (!parseNumber(cell.text, &value)) {
                return fail(error, path, line.number, cell.col,
                            "expected a number, found " + quoted(cell.text));
            }
            values.push_back(value);
        }
    }
    *f = std::move(values);
    return true;
}

}  // namespace facet::rt
