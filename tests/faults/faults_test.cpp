// Fault injection through the command line (issue 13, "Trust"): damaged cache entries, kill -9
// at random moments of `facet emit` and `facet check`, three concurrent checks of one new file,
// unreadable imports and absurd sample counts. Every case: no crash, a clear message, nothing
// stray left behind, and the next run correct. Each test has a private cache (FACET_CACHE).
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "../support/test_util.h"

extern char** environ;

namespace facet {
namespace {

const std::string kFacet = FACET_BINARY;

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void removeTree(const std::string& path) {
    ASSERT_EQ(std::system(("rm -rf '" + path + "'").c_str()), 0);
}

// A small user model; `k` makes each file's code (and so its cache entry) new.
std::string userModel(int k) {
    return "model faults_m {\n"
           "    param albedo: rgb in [0, 1] = (0.8, 0.1, 0.1)\n"
           "    brdf = lambert(albedo) * " +
           std::to_string(1 + k) + "\n}\n";
}

std::string checkCommand(const std::string& cache, const std::string& file) {
    return "FACET_CACHE=" + cache + " " + kFacet + " check " + file +
           " --no-vulkan --count 2000 --seed 3";
}

// The lines of a check's output that describe results (not times, not the cache's state).
std::string results(const std::string& out) {
    std::string kept;
    size_t pos = 0;
    while (pos < out.size()) {
        size_t end = out.find('\n', pos);
        if (end == std::string::npos) end = out.size();
        std::string line = out.substr(pos, end - pos);
        pos = end + 1;
        if (line.rfind("times", 0) == 0 || line.rfind("cpu:", 0) == 0) continue;
        if (line.rfind("all backends agree", 0) == 0) line = "all backends agree";
        kept += line + "\n";
    }
    return kept;
}

// Every file under `dir` (relative path -> contents); folders end in '/'.
void listTree(const std::string& dir, const std::string& rel,
              std::map<std::string, std::string>* out) {
    DIR* d = opendir((dir + rel).c_str());
    if (!d) return;
    std::vector<std::string> names;
    while (dirent* e = readdir(d)) {
        std::string n = e->d_name;
        if (n != "." && n != "..") names.push_back(n);
    }
    closedir(d);
    for (const std::string& n : names) {
        struct stat st {};
        const std::string r = rel + "/" + n;
        if (lstat((dir + r).c_str(), &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
            (*out)[r + "/"] = "";
            listTree(dir, r, out);
        } else {
            (*out)[r] = test::readText(dir + r);
        }
    }
}

std::map<std::string, std::string> tree(const std::string& dir) {
    std::map<std::string, std::string> t;
    listTree(dir, "", &t);
    return t;
}

// Names under `dir` (any depth) that look like a temporary: "*.tmp.*".
std::vector<std::string> strays(const std::string& dir) {
    std::vector<std::string> found;
    for (const auto& [path, text] : tree(dir))
        if (path.find(".tmp.") != std::string::npos) found.push_back(path);
    return found;
}

// Processes of this user whose working folder is under `dir` (the CPU runner compiles there).
std::vector<int> processesWorkingIn(const std::string& dir) {
    std::vector<int> pids;
    char real[PATH_MAX];
    if (!realpath(dir.c_str(), real)) return pids;
    const std::string root = real;
    DIR* d = opendir("/proc");
    if (!d) return pids;
    while (dirent* e = readdir(d)) {
        const int pid = std::atoi(e->d_name);
        if (pid <= 0) continue;
        char cwd[PATH_MAX];
        const std::string link = std::string("/proc/") + e->d_name + "/cwd";
        const ssize_t n = readlink(link.c_str(), cwd, sizeof cwd - 1);
        if (n <= 0) continue;
        cwd[n] = 0;
        if (std::string(cwd).rfind(root, 0) == 0) pids.push_back(pid);
    }
    closedir(d);
    return pids;
}

// Waits up to `seconds` for no process to work under `dir`; returns those still there.
std::vector<int> waitNoProcessesIn(const std::string& dir, double seconds) {
    const double until = now() + seconds;
    std::vector<int> left = processesWorkingIn(dir);
    while (!left.empty() && now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        left = processesWorkingIn(dir);
    }
    return left;
}

// Starts `sh -c "exec CMD"` (so the pid is the command's), output to /dev/null.
pid_t start(const std::string& cmd) {
    const std::string full = "exec env " + cmd + " >/dev/null 2>&1";
    const char* argv[] = {"/bin/sh", "-c", full.c_str(), nullptr};
    pid_t pid = -1;
    if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) !=
        0)
        return -1;
    return pid;
}

// Runs `cmd`, kills it with SIGKILL after `delay` seconds if it is still running. True if it
// was killed; if it finished first, `*took` (may be null) gets how long it ran.
bool runAndKill(const std::string& cmd, double delay, double* took = nullptr) {
    const double t0 = now();
    const pid_t pid = start(cmd);
    if (pid <= 0) return false;
    const double until = t0 + delay;
    int st = 0;
    while (now() < until) {
        if (waitpid(pid, &st, WNOHANG) == pid) {
            if (took) *took = now() - t0;
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    return WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL;
}

// The one cache entry under `cache` (the folder named by a hash), or "".
std::string entryOf(const std::string& cache) {
    for (const auto& [path, text] : tree(cache))
        if (path.size() == 18 && path.back() == '/') return cache + path.substr(0, 17);
    return "";
}

// ---------------------------------------------------------------------------------------------

TEST(FaultsCache, TruncatedEmptyAndGarbageEntriesAreRebuiltWithAWarning) {
    const std::string dir = test::makeTempDir("facet_faults"), cache = dir + "/cache";
    const std::string file = dir + "/m.facet";
    ASSERT_TRUE(test::writeText(file, userModel(0)));
    std::string out;
    ASSERT_EQ(test::runCommand(checkCommand(cache, file), &out), 0) << out;
    const std::string want = results(out);
    const std::string entry = entryOf(cache);
    ASSERT_FALSE(entry.empty()) << out;
    const std::string so = entry + "/libfacet_unit.so";
    const std::string good = test::readText(so);
    ASSERT_GT(good.size(), 1000u);

    struct Damage {
        const char* name;
        std::string bytes;
    };
    std::string garbage = good;
    for (size_t i = 0; i < garbage.size(); i += 7) garbage[i] = static_cast<char>(i * 31);
    const Damage damages[] = {
        {"truncated", good.substr(0, good.size() / 2)}, {"zero-length", ""}, {"garbage", garbage}};
    for (const Damage& d : damages) {
        ASSERT_TRUE(test::writeText(so, d.bytes)) << d.name;
        const int rc = test::runCommand(checkCommand(cache, file), &out);
        EXPECT_EQ(rc, 0) << d.name << "\n" << out;  // -1 for a crash (SIGBUS)
        EXPECT_NE(out.find("facet: warning: the cached library '" + entry + "' is damaged"),
                  std::string::npos)
            << d.name << "\n"
            << out;
        // The rebuilt entry gives the same results, and the next run is a clean hit.
        std::string again;
        EXPECT_EQ(test::runCommand(checkCommand(cache, file), &again), 0) << again;
        EXPECT_EQ(results(again), want) << d.name;
        EXPECT_NE(again.find("(cached)"), std::string::npos) << again;
        EXPECT_EQ(again.find("warning"), std::string::npos) << again;
        EXPECT_TRUE(test::readText(so) == good) << d.name << ": rebuilt to the same bytes";
    }
    EXPECT_TRUE(strays(cache).empty());
    // A manifest that no longer matches is damage too (here: an entry of an older facet).
    ASSERT_EQ(std::remove((entry + "/manifest").c_str()), 0);
    EXPECT_EQ(test::runCommand(checkCommand(cache, file), &out), 0) << out;
    EXPECT_NE(out.find("is damaged: it has no manifest; rebuilding"), std::string::npos) << out;
}

TEST(FaultsKill, EmitKilledAtRandomMomentsLeavesTheOldOrTheNewSet) {
    const std::string dir = test::makeTempDir("facet_faults");
    std::string out;
    // The old set: one file's, the new set: another's (all targets: GLSL, SPIR-V, C++; 13 files
    // each, written in a third of the standard library's time, which keeps the suite short).
    const std::string old_cmd = kFacet + " emit " + FACET_TESTS_DIR + "/in/brushed.facet -o ";
    const std::string new_cmd = kFacet + " emit " + FACET_TESTS_DIR + "/in/plastic.facet -o ";
    ASSERT_EQ(test::runCommand(old_cmd + dir + "/old", &out), 0) << out;
    double t0 = now();
    ASSERT_EQ(test::runCommand(new_cmd + dir + "/new", &out), 0) << out;
    double seconds = now() - t0;
    const auto old_set = tree(dir + "/old"), new_set = tree(dir + "/new");
    ASSERT_GT(new_set.size(), 12u);
    ASSERT_NE(old_set, new_set);

    std::mt19937 rng(13);
    // Files are written at the end of a run: most moments fall in its second half, as a fraction
    // of the run's duration. That duration is the last uninterrupted run's: on a loaded machine
    // one timed run says little about the next (a fixed scale once killed 5 of 20), so the tries
    // go on until 20 were killed (at most 60).
    std::uniform_real_distribution<double> moment(0.3, 1.1);
    int killed = 0, t = 0;
    for (; t < 60 && killed < 20; ++t) {
        // Four folders in turn: 0 does not exist before the run, 1 holds the old set, 2 the old
        // set and a file of the user's (then each top-level folder is replaced on its own), 3
        // whatever the last try there left. The DIR.tmp.PID of a killed try is removed by a later
        // run into the same folder.
        const int kind = t % 4;
        const std::string target = dir + "/t" + std::to_string(kind);
        if (kind == 0) removeTree(target);
        if (kind == 1 || kind == 2) {
            removeTree(target);
            ASSERT_EQ(std::system(("cp -r " + dir + "/old " + target).c_str()), 0);
        }
        if (kind == 2) {
            ASSERT_TRUE(test::writeText(target + "/notes.txt", "mine"));
        }
        const auto before = tree(target);
        killed += runAndKill(new_cmd + target, moment(rng) * seconds, &seconds);
        auto now_set = tree(target);
        if (kind == 2) {
            EXPECT_EQ(now_set["/notes.txt"], "mine");
            now_set.erase("/notes.txt");
            // Each top-level folder is whole: old or new.
            std::map<std::string, std::map<std::string, std::string>> by_top;
            for (const auto& [p, c] : now_set) by_top[p.substr(0, p.find('/', 1))][p] = c;
            for (const auto& [top, files] : by_top) {
                std::map<std::string, std::string> o, n;
                for (const auto& [p, c] : old_set)
                    if (p.rfind(top + "/", 0) == 0 || p == top + "/") o[p] = c;
                for (const auto& [p, c] : new_set)
                    if (p.rfind(top + "/", 0) == 0 || p == top + "/") n[p] = c;
                EXPECT_TRUE(files == o || files == n) << "try " << t << ": " << top;
            }
        } else {
            EXPECT_TRUE(now_set == before || now_set == new_set) << "try " << t;
        }
    }
    EXPECT_EQ(killed, 20) << "of " << t << " tries: the runs should be killed before they finish";
    // The next run into each folder completes the set and removes what killed runs left.
    for (int kind = 0; kind < 4; ++kind) {
        const std::string target = dir + "/t" + std::to_string(kind);
        ASSERT_EQ(test::runCommand(new_cmd + target, &out), 0) << out;
        auto now_set = tree(target);
        if (kind == 2) now_set.erase("/notes.txt");
        EXPECT_EQ(now_set, new_set) << target;
    }
    EXPECT_EQ(strays(dir), std::vector<std::string>{});
}

TEST(FaultsKill, CheckKilledAtRandomMomentsLeavesNoCompilerAndNothingStray) {
    const std::string dir = test::makeTempDir("facet_faults"), cache = dir + "/cache";
    // One file for every try; the tries share the cache, and a killed try's entry is never
    // there, so each compiles until it is killed or finishes.
    std::string out;
    const std::string base = dir + "/base.facet";
    ASSERT_TRUE(test::writeText(base, userModel(100)));
    double t0 = now();
    ASSERT_EQ(test::runCommand(checkCommand(dir + "/cache0", base), &out), 0) << out;
    double seconds = now() - t0;
    std::mt19937 rng(7);
    // Moments are a fraction of the last uninterrupted run's duration. One timed run says little
    // about the next on a loaded machine: with a fixed scale from the first run, 7 of 20 tries
    // once finished before their moment (CI, stop 32). So the tries go on until 20 were killed
    // (at most 60), as the emit test's do.
    std::uniform_real_distribution<double> moment(0.02, 0.8);
    int killed = 0, t = 0;
    std::string last;
    for (; t < 60 && killed < 20; ++t) {
        last = dir + "/k" + std::to_string(t) + ".facet";
        ASSERT_TRUE(test::writeText(last, userModel(200 + t)));
        killed += runAndKill(checkCommand(cache, last), moment(rng) * seconds, &seconds);
        // The compiler (its shell, driver, cc1plus, as, ld) died with facet, at once: a compiler
        // left running would finish on its own a second or two later.
        EXPECT_EQ(waitNoProcessesIn(cache, 0.75), std::vector<int>{}) << "try " << t;
        // Only whole entries: any entry folder has its manifest.
        for (const auto& [path, text] : tree(cache))
            if (path.size() == 18 && path.back() == '/') {
                EXPECT_NE(test::readText(cache + path + "manifest"), "") << path;
            }
    }
    EXPECT_EQ(killed, 20) << "of " << t << " tries: the runs should be killed before they finish";
    // The next run of the last file: the stale temporaries go, the check is complete and right.
    ASSERT_EQ(test::runCommand(checkCommand(cache, last), &out), 0) << out;
    EXPECT_EQ(strays(cache), std::vector<std::string>{});
    std::string fresh;
    ASSERT_EQ(test::runCommand(checkCommand(dir + "/cache1", last), &fresh), 0) << fresh;
    EXPECT_EQ(results(out), results(fresh));
    EXPECT_NE(out.find("all backends agree (1 models"), std::string::npos) << out;
}

TEST(FaultsConcurrency, ThreeChecksOfOneNewFileAgree) {
    const std::string dir = test::makeTempDir("facet_faults"), cache = dir + "/cache";
    for (int t = 0; t < 10; ++t) {
        const std::string file = dir + "/c" + std::to_string(t) + ".facet";
        ASSERT_TRUE(test::writeText(file, userModel(300 + t)));
        std::string outs[3];
        int rcs[3];
        std::vector<std::thread> runs;
        for (int k = 0; k < 3; ++k)
            runs.emplace_back(
                [&, k] { rcs[k] = test::runCommand(checkCommand(cache, file), &outs[k]); });
        for (std::thread& r : runs) r.join();
        int compiled = 0;
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(rcs[k], 0) << "try " << t << "\n" << outs[k];
            EXPECT_EQ(results(outs[k]), results(outs[0])) << "try " << t;
            EXPECT_EQ(outs[k].find("warning"), std::string::npos) << outs[k];
            compiled += outs[k].find("(compiled in") != std::string::npos;
        }
        EXPECT_EQ(compiled, 1) << "try " << t << ": the others wait and use the first's entry";
    }
    EXPECT_EQ(strays(cache), std::vector<std::string>{});
}

TEST(FaultsResources, ImportOfADeviceAFifoOrAHugeFileIsAPositionedError) {
    const std::string dir = test::makeTempDir("facet_faults");
    ASSERT_EQ(mkfifo((dir + "/fifo").c_str(), 0600), 0);
    {
        // 16 MiB + 1 byte, sparse.
        FILE* f = std::fopen((dir + "/huge.facet").c_str(), "wb");
        ASSERT_TRUE(f);
        ASSERT_EQ(std::fseek(f, 16 << 20, SEEK_SET), 0);
        std::fputc('\n', f);
        std::fclose(f);
    }
    struct Case {
        std::string import, message;
    };
    const Case cases[] = {
        {"/dev/zero", "'/dev/zero' is a character device, not a regular file"},
        {dir + "/fifo", "'" + dir + "/fifo' is a pipe (FIFO), not a regular file"},
        {dir + "/huge.facet", "'" + dir + "/huge.facet' is larger than the limit of 16 MiB"},
    };
    for (const Case& c : cases) {
        const std::string file = dir + "/imp.facet";
        ASSERT_TRUE(test::writeText(file, "// imports\nimport \"" + c.import + "\"\n"));
        std::string out;
        const double t0 = now();
        const int rc = test::runCommand(
            "FACET_CACHE=" + dir + "/cache " + kFacet + " check " + file + " --no-vulkan", &out);
        EXPECT_EQ(rc, 1) << out;
        EXPECT_EQ(out.rfind(file + ":2:8: error: " + c.message + "\n", 0), 0u) << out;
        EXPECT_LT(now() - t0, 5.0) << "read nothing, waited for nothing";
        EXPECT_EQ(test::runCommand(kFacet + " list " + c.import, &out), 1) << out;
        EXPECT_EQ(out.rfind("facet: error: " + c.message, 0), 0u) << out;
    }
    EXPECT_EQ(access((dir + "/cache").c_str(), F_OK), -1) << "nothing compiled, nothing written";
}

TEST(FaultsResources, AnAbsurdCountIsAUsageErrorBeforeAnythingIsAllocated) {
    const std::string dir = test::makeTempDir("facet_faults");
    struct Case {
        const char* count;
        const char* message;
    };
    const Case cases[] = {
        {"1000000000000", "facet: --count 1000000000000 is more than facet check runs"},
        {"18446744073709551615", "facet: --count 18446744073709551615 is more than facet"},
        {"99999999999999999999999", "facet: --count needs a positive integer of at most"},
        {"-5", "facet: --count needs a positive integer"},
    };
    for (const Case& c : cases) {
        std::string out;
        const double t0 = now();
        const int rc = test::runCommand("cd " + dir + " && FACET_CACHE=" + dir + "/cache " +
                                            kFacet + " check --no-vulkan --count " + c.count,
                                        &out);
        EXPECT_EQ(rc, 2) << c.count << "\n" << out;
        EXPECT_EQ(out.rfind(c.message, 0), 0u) << out;
        EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
        EXPECT_LT(now() - t0, 5.0);
    }
    EXPECT_EQ(tree(dir), (std::map<std::string, std::string>{})) << "nothing stray";
}

TEST(FaultsInput, SamplesFlagsReachTheReaderAndBadCellsArePositioned) {
    const std::string dir = test::makeTempDir("facet_faults");
    const std::string header =
        "\xEF\xBB\xBFn.x,n.y,n.z,l.x,l.y,l.z,v.x,v.y,v.z,base_color.r,base_color.g,base_color.b,"
        "metallic,roughness\n";
    const std::string eval =
        kFacet + " eval --model standard --backend reference -o " + dir + "/o.csv --samples ";
    struct Case {
        std::string row, flags;
        int rc;
        std::string message;
    };
    const Case cases[] = {
        {"0,0,1,0.6,0,0.8,0,0.6,0.8,0.9,0.5,0.1,5,0.5", "", 1,
         "in.csv:2:39: error: expected metallic in [0, 1] (its declared range), found '5'"},
        {"0,0,1,0.6,0,0.8,0,0.6,0.8,nan,0.5,0.1,0,0.5", "", 1,
         "in.csv:2:27: error: expected a finite number, found 'nan'"},
        {"0,0,1,0.6,0,0.8,0,0.6,0.8,nan,0.5,0.1,0,0.5", " --allow-nonfinite", 0,
         "facet: 1 samples"},
        {"0,0,1,0.6,0,0.8,0,0.6,0.8,1e300,0.5,0.1,0,0.5", "", 1, "which would become inf"},
        {"0,0,2,0.6,0,0.8,0,0.6,0.8,0.9,0.5,0.1,0,0.5", "", 1,
         "in.csv:2:1: error: expected a unit vector n"},
        {"0,0,2,0.6,0,0.8,0,0.6,0.8,0.9,0.5,0.1,0,0.5", " --renormalize", 0,
         "in.csv:2:1: warning: n has length 2; renormalized it"},
        {"", "", 1, "in.csv:2:1: error: expected a row of sample values after the header"},
    };
    for (const Case& c : cases) {
        ASSERT_TRUE(test::writeText(dir + "/in.csv", header + c.row + "\n"));
        std::string out;
        EXPECT_EQ(test::runCommand("cd " + dir + " && " + eval + "in.csv" + c.flags, &out), c.rc)
            << c.row << c.flags << "\n"
            << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << out;
        if (c.rc == 1) {
            EXPECT_EQ(out.rfind("in.csv:2:", 0), 0u) << out;
        }
    }
    // check --samples takes the same flags.
    std::string out;
    ASSERT_TRUE(
        test::writeText(dir + "/in.csv", header + "0,0,1,0.6,0,0.8,0,0.6,0.8,inf,0.5,0.1,0,0.5\n"));
    EXPECT_EQ(test::runCommand("cd " + dir + " && " + kFacet +
                                   " check --model standard --no-vulkan --samples in.csv",
                               &out),
              1)
        << out;
    EXPECT_NE(out.find("in.csv:2:27: error: expected a finite number, found 'inf'"),
              std::string::npos)
        << out;
}

TEST(FaultsInput, AByteOrderMarkIsSkippedInFacetFiles) {
    const std::string dir = test::makeTempDir("facet_faults");
    const std::string file = dir + "/bom.facet";
    ASSERT_TRUE(test::writeText(file, "\xEF\xBB\xBF" + userModel(0)));
    std::string out;
    EXPECT_EQ(test::runCommand(kFacet + " list " + file, &out), 0) << out;
    EXPECT_NE(out.find("faults_m"), std::string::npos) << out;
    // Columns of line 1 count from after the mark: `modle` is at column 1 either way.
    ASSERT_TRUE(test::writeText(file, "\xEF\xBB\xBFmodle m {}\n"));
    EXPECT_EQ(test::runCommand(kFacet + " list " + file, &out), 1) << out;
    EXPECT_EQ(out.rfind(file + ":1:1: error:", 0), 0u) << out;
}

}  // namespace
}  // namespace facet
