// facet_fuzz_smoke: the fuzz target's entry function without libFuzzer, for CI. It replays every
// file of the seed folders (FACET_FUZZ_SEED_DIRS, '|'-separated; regressions/ among them) and a
// fixed number of deterministic mutations of them: bit flips, truncations, deletions,
// duplicated slices and insertions of punctuation, from a fixed-seed generator, so every run
// tries the same inputs. An input that escapes with anything but a CompileError fails the run;
// it is written to facet_fuzz_smoke_failure.facet in the working folder.
//
// usage: facet_fuzz_smoke [--mutations N] [FILE|DIR...]   (default: the seed folders, 4000)
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

namespace {

struct Seed {
    std::string path;
    std::string text;
};

void collect(const fs::path& p, std::vector<Seed>& out) {
    if (fs::is_directory(p)) {
        std::vector<fs::path> files;
        for (const auto& e : fs::recursive_directory_iterator(p))
            if (e.is_regular_file() && e.path().filename() != "README.md")
                files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) collect(f, out);
        return;
    }
    std::ifstream in(p, std::ios::binary);
    if (!in) {
        std::cerr << "facet_fuzz_smoke: cannot read " << p << "\n";
        std::exit(2);
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    out.push_back({p.string(), ss.str()});
}

// The generator's raw output, reduced with a modulo: std::uniform_int_distribution differs
// between standard libraries, this does not.
struct Rng {
    std::mt19937 gen{20240611u};
    size_t below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(gen()) % n; }
};

std::string mutate(const std::string& s, Rng& rng) {
    static const char punct[] = "()[]{},:;.?=+-*/!<>&|\"@#$\\\n\t 0123456789eE_";
    std::string t = s;
    int rounds = 1 + static_cast<int>(rng.below(3));
    for (int r = 0; r < rounds; ++r) {
        size_t pos = rng.below(t.size() + 1);
        switch (rng.below(6)) {
            case 0:  // flip one bit
                if (!t.empty()) t[pos % t.size()] ^= static_cast<char>(1u << rng.below(8));
                break;
            case 1:  // truncate
                t.resize(pos);
                break;
            case 2:  // insert punctuation
                t.insert(pos, 1 + rng.below(3), punct[rng.below(sizeof punct - 1)]);
                break;
            case 3:  // delete a slice
                t.erase(pos, 1 + rng.below(16));
                break;
            case 4: {  // duplicate a slice somewhere else
                size_t len =
                    std::min<size_t>(1 + rng.below(64), t.size() - std::min(pos, t.size()));
                std::string slice = t.substr(pos, len);
                t.insert(rng.below(t.size() + 1), slice);
                break;
            }
            default:  // replace a byte with a random one
                if (!t.empty()) t[pos % t.size()] = static_cast<char>(rng.below(256));
                break;
        }
    }
    return t;
}

bool runOne(const std::string& text, const std::string& what) {
    try {
        LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(text.data()), text.size());
        return true;
    } catch (const std::exception& e) {
        std::cerr << "facet_fuzz_smoke: " << what << ": escaped exception: " << e.what() << "\n";
    } catch (...) {
        std::cerr << "facet_fuzz_smoke: " << what << ": escaped a non-standard exception\n";
    }
    std::ofstream("facet_fuzz_smoke_failure.facet", std::ios::binary) << text;
    std::cerr << "facet_fuzz_smoke: input written to facet_fuzz_smoke_failure.facet\n";
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    size_t mutations = 4000;
    std::vector<std::string> roots;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--mutations" && i + 1 < argc) {
            mutations = std::strtoul(argv[++i], nullptr, 10);
        } else {
            roots.push_back(a);
        }
    }
    if (roots.empty()) {
        std::string list = FACET_FUZZ_SEED_DIRS;
        for (size_t b = 0; b <= list.size();) {
            size_t e = list.find('|', b);
            if (e == std::string::npos) e = list.size();
            if (e > b) roots.push_back(list.substr(b, e - b));
            b = e + 1;
        }
    }
    std::vector<Seed> seeds;
    for (const std::string& r : roots)
        if (fs::exists(r)) collect(r, seeds);
    if (seeds.empty()) {
        std::cerr << "facet_fuzz_smoke: no seed files\n";
        return 2;
    }
    bool ok = true;
    for (const Seed& s : seeds) ok = runOne(s.text, s.path) && ok;
    Rng rng;
    for (size_t i = 0; i < mutations && ok; ++i) {
        const Seed& s = seeds[i % seeds.size()];
        ok = runOne(mutate(s.text, rng), "mutation " + std::to_string(i) + " of " + s.path);
    }
    std::cout << "facet_fuzz_smoke: " << seeds.size() << " seed files, " << mutations
              << " mutations: " << (ok ? "ok" : "FAILED") << "\n";
    return ok ? 0 : 1;
}
