// The CPU backend at hardware speed: the emitted kernels vectorize (GCC's -fopt-info-vec says
// so, for the host's ISA and the portable one), the runner reads records in place and splits
// samples over threads without changing a bit, and a library's cache key follows its flags and
// ISA. No timings are asserted here (bench/ measures them).
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <sstream>

#include "../support/test_util.h"
#include "facet/emit.h"
#include "facet/lower.h"
#include "facet/passes.h"
#include "facet/runtime/check.h"
#include "facet_stdlib.h"

namespace facet::rt {
namespace {

// The standard library's models without exp/log/pow (their loops call libm, which has no vector
// form without -ffast-math): these must vectorize.
Unit arithmeticModels(const Program& prog) {
    Unit u = unitsOf(prog, true)[0];
    Unit out{"facet_vec", {}, {}, {}};
    for (const ModelDecl* m : u.models)
        if (!usesTranscendentals(optimize(lowerModel(*m, Precision::F32)))) out.models.push_back(m);
    return out;
}

// The line numbers of every `<name>_batch` loop in an emitted header.
std::vector<int> batchLoopLines(const std::string& header) {
    std::vector<int> lines;
    std::istringstream in(header);
    std::string line;
    bool in_batch = false;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.find("_batch(std::size_t count") != std::string::npos) in_batch = true;
        if (in_batch && line.find("for (std::size_t i = 0; i < count; ++i)") != std::string::npos) {
            lines.push_back(n);
            in_batch = false;
        }
    }
    return lines;
}

// The lines of `file` where GCC's -fopt-info-vec output (`out`) says a loop vectorized.
std::set<int> vectorizedLines(const std::string& out, const std::string& file) {
    std::set<int> lines;
    const std::string tag = file + ":";
    for (size_t at = out.find(tag); at != std::string::npos; at = out.find(tag, at + 1)) {
        const size_t eol = out.find('\n', at);
        if (out.substr(at, eol - at).find("loop vectorized") != std::string::npos)
            lines.insert(std::atoi(out.c_str() + at + tag.size()));
    }
    return lines;
}

void expectVectorized(CpuArch arch) {
    auto prog = loadProgram({});
    const Unit u = arithmeticModels(*prog);
    ASSERT_GE(u.models.size(), 3u);  // standard, lambert_diffuse, oren_nayar_diffuse, moon
    const std::string dir = test::makeTempDir("facet_vec");
    std::string header;
    for (const OutputFile& f : emitUnits({u}, EmitOptions{{"cpp", "cpp-double"}})) {
        const std::string path = dir + "/" + f.path;
        ASSERT_EQ(std::system(("mkdir -p " + path.substr(0, path.rfind('/'))).c_str()), 0);
        ASSERT_TRUE(test::writeText(path, f.contents));
        if (f.path == "cpp/facet_vec.h") header = f.contents;
    }
    const std::vector<int> loops = batchLoopLines(header);
    ASSERT_EQ(loops.size(), u.models.size());
    // The runner's own command, compiling an object instead of a shared library.
    std::string out;
    const std::string cmd = "cd " + dir + " && " + cpuCompileCommand(arch) +
                            " -fopt-info-vec-optimized -Icpp -Icpp-double -c cpp/facet_vec_abi.cpp"
                            " -o abi.o";
    ASSERT_EQ(test::runCommand(cmd, &out), 0) << out;
    const std::set<int> vectorized = vectorizedLines(out, "cpp/facet_vec.h");
    for (size_t k = 0; k < loops.size(); ++k)
        EXPECT_TRUE(vectorized.count(loops[k]))
            << cpuArchName(arch) << ": the batch loop at cpp/facet_vec.h:" << loops[k]
            << " did not vectorize\n"
            << out.substr(0, 3000);
}

TEST(CpuSpeed, EmittedBatchesVectorizeForTheHost) {
    expectVectorized(CpuArch::Native);
}

TEST(CpuSpeed, EmittedBatchesVectorizeForThePortableTarget) {
    expectVectorized(CpuArch::Portable);
}

// The compiled error analysis (cpp-bounds): every loop over a block that calls no C library
// function (exp, log, pow, erf: no vector form without -ffast-math) vectorizes, for AVX2 and
// AVX-512 (the clones the stdlib's bounds carry). The models: standard, and the ones whose loops
// once did not (cook_torrance_beckmann: GCC 12 cannot vectorize a min of a min in one loop), and
// the longest (metal).
void expectBoundsVectorized(const std::string& march) {
    auto prog = loadProgram({});
    Unit u = unitsOf(*prog, true)[0];
    Unit pick{"facet_bvec", {}, {}, {}};
    for (const ModelDecl* m : u.models)
        if (m->name == "standard" || m->name == "cook_torrance_beckmann" || m->name == "metal")
            pick.models.push_back(m);
    ASSERT_EQ(pick.models.size(), 3u);
    const std::string dir = test::makeTempDir("facet_bvec");
    std::string source;
    for (const OutputFile& f : emitUnits({pick}, EmitOptions{{"cpp-bounds"}}))
        if (f.path == "cpp-bounds/facet_bvec_bounds.cpp") source = f.contents;
    ASSERT_FALSE(source.empty());
    ASSERT_TRUE(test::writeText(dir + "/bounds.cpp", source));
    // The block loops and whether each calls the library.
    std::vector<std::pair<int, bool>> loops;
    std::istringstream in(source);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.find("for (std::size_t j = 0; j < kBlock; ++j)") != std::string::npos)
            loops.push_back({n, false});
        for (const char* call :
             {"std::exp(", "std::exp2(", "std::log(", "std::log2(", "powCall(", "lib::erf("})
            if (!loops.empty() && line.find(call) != std::string::npos) loops.back().second = true;
    }
    ASSERT_GE(loops.size(), 3u);
    std::string out;
    const std::string cmd = "cd " + dir + " && c++ -std=c++17 -O3 -march=" + march +
                            " -ffp-contract=off -fno-math-errno -fno-trapping-math -w"
                            " -DFACET_BOUNDS_NO_CLONES -fopt-info-vec-optimized -c bounds.cpp"
                            " -o bounds.o";
    ASSERT_EQ(test::runCommand(cmd, &out), 0) << out;
    const std::set<int> vectorized = vectorizedLines(out, "bounds.cpp");
    size_t arithmetic = 0;
    for (const auto& [at, calls] : loops) {
        if (calls) continue;
        ++arithmetic;
        EXPECT_TRUE(vectorized.count(at))
            << march << ": the bounds loop at bounds.cpp:" << at << " did not vectorize";
    }
    EXPECT_GE(arithmetic, 3u);
}

TEST(CpuSpeed, CompiledBoundsVectorizeForAvx2) {
    expectBoundsVectorized("x86-64-v3");
}

TEST(CpuSpeed, CompiledBoundsVectorizeForAvx512) {
    expectBoundsVectorized("x86-64-v4");
}

TEST(CpuSpeed, CompileCommandNamesTheIsaAndTheOptimization) {
    EXPECT_NE(cpuCompileCommand(CpuArch::Native).find(" -O3 -march=native "), std::string::npos);
    EXPECT_EQ(cpuCompileCommand(CpuArch::Portable).find("-march"), std::string::npos);
    for (CpuArch a : {CpuArch::Native, CpuArch::Portable}) {
        const std::string c = cpuCompileCommand(a);
        EXPECT_NE(c.find("-ffp-contract=off"), std::string::npos) << c;
        EXPECT_NE(c.find("-fno-math-errno"), std::string::npos) << c;
        EXPECT_NE(c.find("-fno-trapping-math"), std::string::npos) << c;
        EXPECT_EQ(c.find("fast-math"), std::string::npos) << c;
    }
    CpuArch a;
    EXPECT_TRUE(parseCpuArch("portable", &a) && a == CpuArch::Portable);
    EXPECT_TRUE(parseCpuArch("native", &a) && a == CpuArch::Native);
    EXPECT_FALSE(parseCpuArch("avx2", &a));
    EXPECT_FALSE(hostCpuFingerprint().empty());  // Linux has /proc/cpuinfo
    EXPECT_NE(builtinCpuFlags().find("-O3"), std::string::npos);
}

// One user file compiled for each ISA: two cache entries, each command in its report.
TEST(CpuSpeed, CacheKeyFollowsTheIsa) {
    const std::string dir = test::makeTempDir("facet_arch");
    const std::string path = dir + "/arch.facet";
    ASSERT_TRUE(test::writeText(path,
                                "model m {\n    param a: float in [0, 1] = 0.5\n"
                                "    brdf = lambert(a)\n}\n"));
    auto prog = loadProgram({path});
    UnitCode native, portable, again;
    std::string err;
    const std::string cache = dir + "/cache";
    ASSERT_TRUE(prepareUnits(unitsOf(*prog, false), false, cache, &native, &err, false, "",
                             CpuArch::Native))
        << err;
    ASSERT_TRUE(prepareUnits(unitsOf(*prog, false), false, cache, &portable, &err, false, "",
                             CpuArch::Portable))
        << err;
    ASSERT_TRUE(
        prepareUnits(unitsOf(*prog, false), false, cache, &again, &err, false, "", CpuArch::Native))
        << err;
    EXPECT_NE(native.compile.so_path, portable.compile.so_path);
    EXPECT_EQ(native.compile.so_path, again.compile.so_path);
    EXPECT_FALSE(native.compile.cache_hit);
    EXPECT_FALSE(portable.compile.cache_hit);
    EXPECT_TRUE(again.compile.cache_hit);
    EXPECT_NE(native.compile.command.find("-march=native"), std::string::npos);
    EXPECT_EQ(portable.compile.command.find("-march"), std::string::npos);
}

// The standard model's samples: enough for several threads, not a multiple of a block.
SampleSet standardSamples(UnitCode* code, std::unique_ptr<Program>* prog, size_t n) {
    *prog = loadProgram({});
    std::string err;
    EXPECT_TRUE(prepareUnits(unitsOf(**prog, true), true, "", code, &err, false, "standard"))
        << err;
    return generateSamples(paramSpecs(code->f32.at(0)), n, 7);
}

TEST(CpuSpeed, SameBitsOnEveryThreadCountAndAsTheScalarFunction) {
    UnitCode code;
    std::unique_ptr<Program> prog;
    const size_t n = 40 * FACET_ABI_BLOCK + 77;
    const SampleSet s = standardSamples(&code, &prog, n);
    const CpuModel* m = code.cpu->find("standard");
    ASSERT_TRUE(m);
    std::vector<float> f1, f;
    std::vector<double> d1, d;
    runCpuF32(*m, s, &f1, 1);
    runCpuF64(*m, s, &d1, 1);
    ASSERT_EQ(f1.size(), n * 3);
    for (unsigned t : {2u, 3u, 7u, 0u}) {
        runCpuF32(*m, s, &f, t);
        runCpuF64(*m, s, &d, t);
        EXPECT_EQ(std::memcmp(f.data(), f1.data(), f1.size() * sizeof(float)), 0) << t;
        EXPECT_EQ(std::memcmp(d.data(), d1.data(), d1.size() * sizeof(double)), 0) << t;
    }
    // The scalar function of the same header, compiled here without vectorization, gives the
    // same bits: vector sqrt and division are correctly rounded, nothing is contracted.
    size_t lit = 0;
    for (size_t i = 0; i < n; ++i) {
        const float* r = s.record(i);
        facet::Geometry g{
            {r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {r[6], r[7], r[8]}, {r[9], r[10], r[11]}};
        const glm::vec3 v = facet::f32::model_standard(g, {r[12], r[13], r[14]}, r[15], r[16]);
        for (int c = 0; c < 3; ++c) {
            const float got = f1[i * 3 + c];
            ASSERT_EQ(std::memcmp(&got, &v[c], sizeof got), 0)
                << "sample " << i << " channel " << c << ": " << got << " vs " << v[c];
        }
        lit += v[0] != 0.0f;
    }
    EXPECT_GT(lit, n / 2);
}

TEST(CpuSpeed, ColumnsAndRecordsGiveTheSameBits) {
    UnitCode code;
    std::unique_ptr<Program> prog;
    const size_t n = 9 * FACET_ABI_BLOCK + 13;
    const SampleSet s = standardSamples(&code, &prog, n);
    const CpuModel* m = code.cpu->find("standard");
    ASSERT_TRUE(m);
    std::vector<std::vector<float>> cols(s.stride, std::vector<float>(n));
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < s.stride; ++c) cols[c][i] = s.record(i)[c];
    std::vector<const float*> in;
    for (auto& c : cols) in.push_back(c.data());
    std::vector<float> r(n), g(n), b(n), rec;
    float* out[3] = {r.data(), g.data(), b.data()};
    runCpuColumnsF32(*m, n, in.data(), out, 2);
    runCpuF32(*m, s, &rec, 2);
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(std::memcmp(&rec[i * 3 + c], &out[c][i], sizeof(float)), 0)
                << "sample " << i << " channel " << c;
}

}  // namespace
}  // namespace facet::rt
