// Sample and result CSV files: round trips, column handling, and one test per error kind with
// its exact position.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>

#include "facet/runtime/samples.h"

namespace facet::rt {
namespace {

ParamSpec param(const char* name, Type type, double d0, double d1 = 0, double d2 = 0) {
    ParamSpec p;
    p.name = name;
    p.type = type;
    p.default_value[0] = d0, p.default_value[1] = d1, p.default_value[2] = d2;
    return p;
}

// Record offsets: 12 alpha, 13-15 albedo, 16 metal.
std::vector<ParamSpec> params() {
    ParamSpec alpha = param("alpha", Type::Float, 0.5);
    alpha.has_range = true, alpha.lo = 0.01, alpha.hi = 1;
    return {alpha, param("albedo", Type::Rgb, 0.8, 0.5, 0.25), param("metal", Type::Bool, 1)};
}

const char* kDirs = "n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z";
const char* kRow = "0,0,1,0.6,0,0.8,0,0.6,0.8";

bool bitsEqual(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

std::string parseError(const std::string& text, bool needs_tangent = false) {
    SampleSet s;
    std::string error;
    EXPECT_FALSE(parseSamplesCsv("in.csv", text, params(), needs_tangent, &s, &error));
    EXPECT_EQ(s.count(), 0u) << "output untouched on error";
    return error;
}

// params() without ranges, for round trips of values outside them.
std::vector<ParamSpec> unrangedParams() {
    std::vector<ParamSpec> p = params();
    for (ParamSpec& q : p) q.has_range = false;
    return p;
}

CsvOptions allowNonfinite() {
    CsvOptions o;
    o.allow_nonfinite = true;
    return o;
}

TEST(SamplesCsv, FormatThenParseIsBitExact) {
    SampleSet in = generateSamples(params(), 3000, 5);
    const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(),
                              std::numeric_limits<float>::denorm_min(),
                              -std::numeric_limits<float>::denorm_min() * 1234,
                              std::numeric_limits<float>::min() / 3,
                              std::numeric_limits<float>::min(),
                              std::numeric_limits<float>::max(),
                              -std::numeric_limits<float>::max(),
                              -0.0f,
                              0.0f,
                              1.0f / 3,
                              16777217.0f,
                              1e-7f};
    const size_t nspecial = sizeof specials / sizeof specials[0];
    // In the parameters alpha and albedo (offsets 12-15; not the bool "metal" at 16): the
    // directions must stay unit vectors.
    for (size_t i = 0; i < 200; ++i) {
        const size_t at = i * 7 % in.data.size();
        if (at % in.stride >= 12 && at % in.stride < 16) in.data[at] = specials[i % nspecial];
    }
    std::vector<double> f(in.count() * 3);
    for (size_t i = 0; i < f.size(); ++i)
        f[i] = float(std::sin(double(i)));  // 9 digits round-trip floats
    const std::string text = formatResultsCsv(in, f.data(), 9);

    SampleSet out;
    std::string error;
    ASSERT_TRUE(
        parseSamplesCsv("r.csv", text, unrangedParams(), true, &out, &error, allowNonfinite()))
        << error;
    EXPECT_EQ(out.columns, in.columns);
    EXPECT_EQ(out.stride, in.stride);
    ASSERT_EQ(out.data.size(), in.data.size());
    for (size_t i = 0; i < in.data.size(); ++i) {
        ASSERT_TRUE(bitsEqual(out.data[i], in.data[i]))
            << "value " << i << ": " << in.data[i] << " read back as " << out.data[i];
    }
    ASSERT_EQ(out.region.size(), in.count());
    for (uint8_t r : out.region) EXPECT_EQ(r, uint8_t(Region::User));

    std::vector<double> back;
    ASSERT_TRUE(parseResultsCsv("r.csv", text, &back, &error)) << error;
    ASSERT_EQ(back.size(), f.size());
    for (size_t i = 0; i < f.size(); ++i) EXPECT_EQ(float(back[i]), float(f[i])) << i;
}

TEST(SamplesCsv, SeventeenDigitResultsRoundTripExactly) {
    SampleSet in = generateSamples({}, 500, 9);
    std::vector<double> f(in.count() * 3);
    uint64_t x = 12345;
    for (size_t i = 0; i < f.size(); ++i) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        uint64_t bits = x ^ (x >> 29);
        std::memcpy(&f[i], &bits, sizeof bits);
        if (!std::isfinite(f[i])) f[i] = double(i);
    }
    const double specials[] = {0.1,
                               -0.0,
                               std::numeric_limits<double>::denorm_min(),
                               std::numeric_limits<double>::min() / 7,
                               std::numeric_limits<double>::max(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::quiet_NaN(),
                               1.0 / 3};
    for (size_t k = 0; k < sizeof specials / sizeof specials[0]; ++k) f[k * 5] = specials[k];
    const std::string text = formatResultsCsv(in, f.data(), 17);
    std::vector<double> back;
    std::string error;
    ASSERT_TRUE(parseResultsCsv("r.csv", text, &back, &error)) << error;
    ASSERT_EQ(back.size(), f.size());
    for (size_t i = 0; i < f.size(); ++i) {
        if (std::isnan(f[i])) {
            EXPECT_TRUE(std::isnan(back[i])) << i;
        } else {
            EXPECT_EQ(std::memcmp(&back[i], &f[i], sizeof(double)), 0)
                << i << ": " << f[i] << " read back as " << back[i];
        }
    }
}

TEST(SamplesCsv, SpecialValuesAreWrittenByName) {
    SampleSet in = generateSamples({}, 1, 1);
    in.data[0] = std::numeric_limits<float>::quiet_NaN();
    in.data[1] = -std::numeric_limits<float>::infinity();
    in.data[2] = -0.0f;
    const double f[3] = {std::numeric_limits<double>::infinity(), 0.5, 1.0 / 3};
    const std::string text = formatResultsCsv(in, f, 17);
    const std::string header = "n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z,t.x,t.y,t.z,f.r,f.g,f.b\n";
    ASSERT_EQ(text.substr(0, header.size()), header);
    EXPECT_EQ(text.substr(header.size(), 12), "nan,-inf,-0,");
    EXPECT_NE(text.find(",inf,0.5,0.33333333333333331\n"), std::string::npos) << text;
}

TEST(SamplesCsv, ColumnsInAnyOrderDefaultsAndDerivedTangent) {
    const std::string text =
        "albedo.b, v.z,v.y,v.x,l.z,l.y,l.x,n.z,n.y,n.x ,albedo.g,albedo.r\r\n"
        "0.125,0.8,0.6,0,0.8,0,0.6,0,0,1,0.25,1e0\r\n"
        "\t-0 , inf,-inf,nan,+1,1e-50,1e50,0.8,0,0.6,0,1\r\n"
        "\r\n"
        "  \n";
    SampleSet s;
    std::string error;
    ASSERT_TRUE(parseSamplesCsv("in.csv", text, params(), false, &s, &error, allowNonfinite()))
        << error;
    ASSERT_EQ(s.count(), 2u);
    const float* r = s.record(0);
    const float want[] = {1, 0, 0, 0.6f, 0, 0.8f, 0, 0.6f, 0.8f};
    for (int k = 0; k < 9; ++k) EXPECT_EQ(r[k], want[k]) << k;
    // T derived: unit, perpendicular to N.
    EXPECT_NEAR(r[9] * r[9] + r[10] * r[10] + r[11] * r[11], 1, 1e-6);
    EXPECT_EQ(r[9] * r[0] + r[10] * r[1] + r[11] * r[2], 0);
    EXPECT_EQ(r[12], 0.5f);    // alpha: default
    EXPECT_EQ(r[13], 1.0f);    // albedo.r
    EXPECT_EQ(r[14], 0.25f);   // albedo.g
    EXPECT_EQ(r[15], 0.125f);  // albedo.b
    EXPECT_EQ(r[16], 1.0f);    // metal: default
    const float* q = s.record(1);
    EXPECT_TRUE(bitsEqual(q[0], 0.6f));
    EXPECT_EQ(q[3], std::numeric_limits<float>::infinity());  // 1e50 rounds to float inf
    EXPECT_TRUE(bitsEqual(q[4], 0.0f));                       // 1e-50 rounds to 0
    EXPECT_EQ(q[5], 1.0f);
    EXPECT_TRUE(std::isnan(q[6]));
    EXPECT_EQ(q[7], -std::numeric_limits<float>::infinity());
    EXPECT_EQ(q[8], std::numeric_limits<float>::infinity());
    EXPECT_TRUE(bitsEqual(q[15], -0.0f));
    EXPECT_EQ(s.region, std::vector<uint8_t>(2, uint8_t(Region::User)));
}

TEST(SamplesCsv, OutOfDoubleRangeNumbersWithAllowNonfinite) {
    SampleSet s;
    std::string error;
    const std::string text = std::string(kDirs) + ",alpha\n" + kRow + ",1e400\n" + kRow +
                             ",-0.001e-400\n" + kRow + ",-123.5e307\n";
    ASSERT_TRUE(parseSamplesCsv("in.csv", text, params(), false, &s, &error, allowNonfinite()))
        << error;
    EXPECT_EQ(s.record(0)[12], std::numeric_limits<float>::infinity());
    EXPECT_TRUE(bitsEqual(s.record(1)[12], -0.0f));
    EXPECT_EQ(s.record(2)[12], -std::numeric_limits<float>::infinity());
}

TEST(SamplesCsv, ReadsAFile) {
    const std::string path = ::testing::TempDir() + "facet_samples_read.csv";
    {
        std::ofstream out(path, std::ios::binary);
        out << kDirs << ",t.x,t.y,t.z,metal\n" << kRow << ",1,0,0,0\n";
    }
    SampleSet s;
    std::string error;
    ASSERT_TRUE(readSamplesCsv(path, params(), true, &s, &error)) << error;
    ASSERT_EQ(s.count(), 1u);
    EXPECT_EQ(s.record(0)[9], 1.0f);
    EXPECT_EQ(s.record(0)[16], 0.0f);
    std::remove(path.c_str());
    EXPECT_FALSE(readSamplesCsv(path, params(), true, &s, &error));
    EXPECT_EQ(error, path + ": error: cannot read the file (No such file or directory)");
}

// Values a model cannot be judged on: each reported at its cell (issue 13, part 4).

TEST(SamplesCsvValues, NonFiniteCells) {
    const std::string tail = " (--allow-nonfinite accepts NaN and infinities)";
    EXPECT_EQ(parseError(std::string(kDirs) + "\n" + kRow + "\n0,0,1,nan,0,0.8,0,0.6,0.8\n"),
              "in.csv:3:7: error: expected a finite number, found 'nan'" + tail);
    EXPECT_EQ(parseError(std::string(kDirs) + ",alpha\n" + kRow + ", -inf\n"),
              "in.csv:2:28: error: expected a finite number, found '-inf'" + tail);
    EXPECT_EQ(parseError(std::string(kDirs) + "\n0,0,+inf,0.6,0,0.8,0,0.6,0.8\n"),
              "in.csv:2:5: error: expected a finite number, found '+inf'" + tail);
}

TEST(SamplesCsvValues, NumbersOutsideFloatsRange) {
    // FLT_MAX = 3.40282347e38; the smallest subnormal 2^-149 = 1.4e-45 (half of it rounds to 0).
    const std::string tail = " (--allow-nonfinite accepts NaN and infinities)";
    const std::string head = std::string(kDirs) + ",albedo.r,albedo.g,albedo.b\n" + kRow + ",";
    EXPECT_EQ(parseError(head + "1e300,0,0\n"),
              "in.csv:2:27: error: expected a number within float's range (magnitude at most "
              "3.40282347e38), found '1e300', which would become inf" +
                  tail);
    EXPECT_EQ(parseError(head + "0,-3.5e38,0\n"),
              "in.csv:2:29: error: expected a number within float's range (magnitude at most "
              "3.40282347e38), found '-3.5e38', which would become -inf" +
                  tail);
    EXPECT_EQ(parseError(head + "0,0,1e400\n"),
              "in.csv:2:31: error: expected a number within float's range (magnitude at most "
              "3.40282347e38), found '1e400', which would become inf" +
                  tail);
    EXPECT_EQ(parseError(head + "1e-400,0,0\n"),
              "in.csv:2:27: error: expected a number within float's range (a nonzero magnitude "
              "at least 1.4e-45), found '1e-400', which would become 0" +
                  tail);
    EXPECT_EQ(parseError(head + "0.7e-45,0,0\n").substr(0, 30), "in.csv:2:27: error: expected a");
    // Representable: the largest float, a subnormal, and zero written in many ways.
    SampleSet s;
    std::string error;
    ASSERT_TRUE(parseSamplesCsv("in.csv", head + "3.40282347e38,1e-40,-0.0e-999\n", params(), false,
                                &s, &error))
        << error;
    EXPECT_EQ(s.record(0)[13], std::numeric_limits<float>::max());
    EXPECT_EQ(s.record(0)[14], 1e-40f);
    EXPECT_GT(s.record(0)[14], 0.0f);
    EXPECT_TRUE(bitsEqual(s.record(0)[15], -0.0f));
}

TEST(SamplesCsvValues, ParameterOutsideItsDeclaredRange) {
    // alpha in [0.01, 1].
    EXPECT_EQ(parseError(std::string(kDirs) + ",alpha\n" + kRow + ",5\n"),
              "in.csv:2:27: error: expected alpha in [0.01, 1] (its declared range), found '5'");
    EXPECT_EQ(parseError(std::string(kDirs) + ",alpha\n" + kRow + ",0.5\n" + kRow + ",0.0099\n"),
              "in.csv:3:27: error: expected alpha in [0.01, 1] (its declared range), found "
              "'0.0099'");
    std::vector<ParamSpec> p = params();
    p[1].has_range = true, p[1].lo = 0, p[1].hi = 1;  // albedo: each channel
    SampleSet s;
    std::string error;
    EXPECT_FALSE(parseSamplesCsv(
        "in.csv", std::string(kDirs) + ",albedo.r,albedo.g,albedo.b\n" + kRow + ",0,1,-0.25\n", p,
        false, &s, &error));
    EXPECT_EQ(error,
              "in.csv:2:31: error: expected albedo.b in [0, 1] (its declared range), found "
              "'-0.25'");
    // The endpoints themselves (as floats) are inside; NaN with --allow-nonfinite skips it.
    ASSERT_TRUE(parseSamplesCsv(
        "in.csv",
        std::string(kDirs) + ",alpha\n" + kRow + ",0.01\n" + kRow + ",1\n" + kRow + ",nan\n",
        params(), false, &s, &error, allowNonfinite()))
        << error;
    EXPECT_EQ(s.record(0)[12], 0.01f);
    EXPECT_TRUE(std::isnan(s.record(2)[12]));
}

TEST(SamplesCsvValues, DirectionsMustBeUnitVectors) {
    const std::string tail = " (|length - 1| > 1e-5; --renormalize normalizes such vectors)";
    EXPECT_EQ(parseError(std::string(kDirs) + "\n0,0,2,0.6,0,0.8,0,0.6,0.8\n"),
              "in.csv:2:1: error: expected a unit vector n (n.x, n.y, n.z), found one of length 2" +
                  tail);
    // The cell of the vector's x component, wherever it is.
    EXPECT_EQ(parseError("v.x,v.y,v.z,n.x,n.y,n.z,l.z,l.y,l.x\n0,0.6,0.8,0,0,1,0.8,0,0.5\n")
                  .substr(0, 60),
              "in.csv:2:23: error: expected a unit vector l (l.x, l.y, l.z)");
    // The threshold: |len - 1| <= 1e-5 passes, 1.1e-5 does not (float(1.0000089) ~ 1.0000089).
    SampleSet s;
    std::string error;
    EXPECT_TRUE(parseSamplesCsv("in.csv",
                                std::string(kDirs) + "\n0,0,1.0000089,0.6,0,0.8,0,0.6,0.8\n",
                                params(), false, &s, &error))
        << error;
    EXPECT_EQ(parseError(std::string(kDirs) + "\n0,0,1,0.6,0,0.8,0,0,0.999989\n").substr(0, 60),
              "in.csv:2:17: error: expected a unit vector v (v.x, v.y, v.z)");
    EXPECT_EQ(parseError(std::string(kDirs) + "\n0,0,1,0,0,0,0,0.6,0.8\n"),
              "in.csv:2:7: error: expected a unit vector l (l.x, l.y, l.z), found a zero vector");
    EXPECT_EQ(parseError(std::string(kDirs) + ",t.x,t.y,t.z\n" + kRow + ",0,0,0\n", true),
              "in.csv:2:27: error: expected a unit vector t (t.x, t.y, t.z), found a zero vector");
}

TEST(SamplesCsvValues, RenormalizeWithAWarning) {
    CsvOptions o;
    o.renormalize = true;
    SampleSet s;
    std::string error;
    std::vector<std::string> warnings;
    ASSERT_TRUE(parseSamplesCsv("in.csv",
                                std::string(kDirs) + "\n" + kRow + "\n0,0,2,3,0,4,0,0.6,0.8\n",
                                params(), false, &s, &error, o, &warnings))
        << error;
    // (0,0,2)/2 and (3,0,4)/5, exactly: 0.6 and 0.8 are their float roundings.
    const float want[] = {0, 0, 1, 0.6f, 0, 0.8f};
    for (int k = 0; k < 6; ++k) EXPECT_EQ(s.record(1)[k], want[k]) << k;
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0],
              "in.csv:3:1: warning: n has length 2; renormalized it and 1 more vectors of this "
              "file whose length differed from 1 by more than 1e-5");
    // A zero vector has no direction: an error still.
    EXPECT_FALSE(parseSamplesCsv("in.csv", std::string(kDirs) + "\n0,0,0,0.6,0,0.8,0,0.6,0.8\n",
                                 params(), false, &s, &error, o, &warnings));
    EXPECT_EQ(error,
              "in.csv:2:1: error: expected a unit vector n (n.x, n.y, n.z), found a zero vector");
}

TEST(SamplesCsvValues, HeaderOnlyIsAnError) {
    EXPECT_EQ(parseError(std::string(kDirs) + "\n"),
              "in.csv:2:1: error: expected a row of sample values after the header, found none");
    EXPECT_EQ(parseError(std::string(kDirs) + "\r\n\r\n\n"),
              "in.csv:2:1: error: expected a row of sample values after the header, found none");
}

TEST(SamplesCsvValues, AByteOrderMarkIsSkipped) {
    const std::string bom = "\xEF\xBB\xBF";
    SampleSet s;
    std::string error;
    ASSERT_TRUE(
        parseSamplesCsv("in.csv", bom + kDirs + "\n" + kRow + "\n", params(), false, &s, &error))
        << error;
    EXPECT_EQ(s.count(), 1u);
    // Columns of line 1 count from after the mark, as if it were not there.
    EXPECT_EQ(parseError(bom + "n.x,n.y,roughness\n"),
              parseError(std::string("n.x,n.y,roughness\n")));
    std::vector<double> f;
    ASSERT_TRUE(parseResultsCsv("r.csv", bom + "f.r,f.g,f.b\n1,2,3\n", &f, &error)) << error;
    EXPECT_EQ(f, (std::vector<double>{1, 2, 3}));
}

TEST(SamplesCsvValues, ReadingAFolderOrADeviceFailsPlainly) {
    SampleSet s;
    std::string error;
    EXPECT_FALSE(readSamplesCsv("/dev/zero", params(), false, &s, &error));
    EXPECT_EQ(error, "/dev/zero: error: cannot read the file (not a regular file)");
    EXPECT_FALSE(readSamplesCsv("/tmp", params(), false, &s, &error));
    EXPECT_EQ(error, "/tmp: error: cannot read the file (not a regular file)");
}

// Errors, one per kind.

TEST(SamplesCsvErrors, EmptyFile) {
    EXPECT_EQ(parseError(""),
              "in.csv:1:1: error: expected a header row of column names, found "
              "an empty file");
    EXPECT_EQ(parseError("\n \r\n"),
              "in.csv:1:1: error: expected a header row of column names, "
              "found an empty file");
}

TEST(SamplesCsvErrors, NoHeader) {
    EXPECT_EQ(parseError("\n" + std::string(kDirs) + "\n"),
              "in.csv:1:1: error: expected a header row of column names, found an empty line");
}

TEST(SamplesCsvErrors, MissingRequiredColumn) {
    // Column 32 is just past the end of the header.
    EXPECT_EQ(parseError("n.x,n.y,n.z,l.x,l.y,l.z,v.x,v.z\n"),
              "in.csv:1:32: error: expected a column 'v.y', found none in the header");
    EXPECT_EQ(parseError(std::string(kDirs) + "\r\n" + kRow + "\r\n", true),
              "in.csv:1:36: error: expected a column 't.x' (the model needs a tangent), found "
              "none in the header");
}

TEST(SamplesCsvErrors, UnknownColumn) {
    const std::string error = parseError("n.x,n.y,n.z,roughness,l.x,l.y,l.z,v.x,v.y,v.z\n");
    EXPECT_EQ(error.rfind("in.csv:1:13: error: expected a column name (n.x ... v.z, t.x t.y t.z, "
                          "f.r f.g f.b, alpha, albedo.r/g/b, metal), found 'roughness'",
                          0),
              0u)
        << error;
    const std::string rgb = parseError(std::string(kDirs) + ", albedo\n");
    EXPECT_EQ(rgb.rfind("in.csv:1:38: error: expected a column name", 0), 0u) << rgb;
    EXPECT_NE(rgb.find("found 'albedo' (an rgb parameter is given as albedo.r, albedo.g and "
                       "albedo.b)"),
              std::string::npos)
        << rgb;
    EXPECT_EQ(parseError(std::string(kDirs) + ",,alpha\n"),
              "in.csv:1:37: error: expected a column name, found an empty cell");
}

TEST(SamplesCsvErrors, DuplicateColumn) {
    EXPECT_EQ(parseError(std::string(kDirs) + ",alpha,n.y\n"),
              "in.csv:1:43: error: expected each column once, found 'n.y' again (first at "
              "column 5)");
}

TEST(SamplesCsvErrors, NonNumericCell) {
    EXPECT_EQ(parseError(std::string(kDirs) + "\n" + kRow + "\n0,0,1,0.6,0,0.8,0, 0.6x ,0.8\n"),
              "in.csv:3:20: error: expected a number, found '0.6x'");
    EXPECT_EQ(parseError(std::string(kDirs) + "\n0,0,1,,0,0.8,0,0.6,0.8\n"),
              "in.csv:2:7: error: expected a number, found an empty cell");
    EXPECT_EQ(parseError(std::string(kDirs) + "\n0,0,1,0x1p-3,0,0.8,0,0.6,0.8\n"),
              "in.csv:2:7: error: expected a number, found '0x1p-3'");
    EXPECT_EQ(parseError(std::string(kDirs) + ",metal\n" + kRow + ",0.5\n"),
              "in.csv:2:27: error: expected 0 or 1 for the bool parameter 'metal', found '0.5'");
}

TEST(SamplesCsvErrors, WrongNumberOfCells) {
    // Too few: where the row ended (CRLF not counted).
    EXPECT_EQ(parseError(std::string(kDirs) + "\r\n" + kRow + "\r\n0,0,1,0.6,0,0.8,0,0.6\r\n"),
              "in.csv:3:22: error: expected 9 cells, found 8");
    // Too many: where the extra cell starts.
    EXPECT_EQ(parseError(std::string(kDirs) + "\n" + kRow + ", 7\n"),
              "in.csv:2:28: error: expected 9 cells, found 10");
    // A blank line before the end of the data.
    EXPECT_EQ(parseError(std::string(kDirs) + "\n" + kRow + "\n\n" + kRow + "\n"),
              "in.csv:3:1: error: expected 9 cells, found an empty line");
}

TEST(SamplesCsvErrors, PartialRgbColumns) {
    EXPECT_EQ(parseError(std::string(kDirs) + ",albedo.b,alpha,albedo.r\n"),
              "in.csv:1:37: error: expected all of albedo.r, albedo.g and albedo.b or none, found "
              "only albedo.r and albedo.b");
    EXPECT_EQ(parseError(std::string(kDirs) + ",t.y\n"),
              "in.csv:1:37: error: expected all of t.x, t.y and t.z or none, found only t.y");
}

TEST(SamplesCsvErrors, ResultsFile) {
    std::vector<double> f;
    std::string error;
    EXPECT_FALSE(parseResultsCsv("r.csv", "", &f, &error));
    EXPECT_EQ(error,
              "r.csv:1:1: error: expected a header row of column names, found an empty file");
    EXPECT_FALSE(parseResultsCsv("r.csv", "a,f.r,f.g\n1,2,3\n", &f, &error));
    EXPECT_EQ(error, "r.csv:1:10: error: expected a column 'f.b', found none in the header");
    EXPECT_FALSE(parseResultsCsv("r.csv", "f.r,f.g,f.b,f.g\n", &f, &error));
    EXPECT_EQ(error,
              "r.csv:1:13: error: expected each column once, found 'f.g' again (first at "
              "column 5)");
    EXPECT_FALSE(parseResultsCsv("r.csv", "f.r,f.g,f.b\n1,2,3\n1,two,3\n", &f, &error));
    EXPECT_EQ(error, "r.csv:3:3: error: expected a number, found 'two'");
    EXPECT_FALSE(parseResultsCsv("r.csv", "f.r,f.g,f.b\n1,2\n", &f, &error));
    EXPECT_EQ(error, "r.csv:2:4: error: expected 3 cells, found 2");
    ASSERT_TRUE(parseResultsCsv("r.csv", "x,f.b,f.g,f.r\nzz,3,2,1\n\n", &f, &error)) << error;
    EXPECT_EQ(f, (std::vector<double>{1, 2, 3}));
}

}  // namespace
}  // namespace facet::rt
