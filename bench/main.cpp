// The benchmark executable's entry point: Google Benchmark's own flags, plus --smoke; after the
// run, the summary of ratios (bench_util.h addRatio), each facet figure over its baseline.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "bench_util.h"

namespace facet::bench {
namespace {

bool g_smoke = false;

struct Ratio {
    std::string label, figure, baseline, counter;
};
std::vector<Ratio>& ratios() {
    static std::vector<Ratio> r;
    return r;
}

// The console reporter, remembering each benchmark's counters: the median aggregate when the
// run has repetitions, else the single run.
class Recorder : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run>& reports) override {
        for (const Run& r : reports) {
            if (r.error_occurred) continue;
            const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
            if (r.run_type == Run::RT_Aggregate && !median) continue;
            const std::string name = r.run_name.str();
            if (!median && medians_.count(name)) continue;
            for (const auto& [k, c] : r.counters) {
                if (median)
                    medians_[name][k] = c.value;
                else
                    single_[name][k] = c.value;
            }
        }
        ConsoleReporter::ReportRuns(reports);
    }
    bool find(const std::string& name, const std::string& counter, double* v) const {
        for (const auto* m : {&medians_, &single_}) {
            auto it = m->find(name);
            if (it == m->end()) continue;
            auto c = it->second.find(counter);
            if (c == it->second.end()) continue;
            *v = c->second;
            return true;
        }
        return false;
    }

  private:
    std::map<std::string, std::map<std::string, double>> medians_, single_;
};

}  // namespace

bool smoke() {
    return g_smoke;
}

bool addRatio(const std::string& label, const std::string& figure, const std::string& baseline,
              const std::string& counter) {
    ratios().push_back({label, figure, baseline, counter});
    return true;
}

}  // namespace facet::bench

int main(int argc, char** argv) {
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--smoke") == 0)
            facet::bench::g_smoke = true;
        else
            args.push_back(argv[i]);
    }
    int n = static_cast<int>(args.size());
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
    facet::bench::Recorder recorder;
    benchmark::RunSpecifiedBenchmarks(&recorder);
    benchmark::Shutdown();
    bool header = false;
    for (const auto& r : facet::bench::ratios()) {
        double f = 0, b = 0;
        if (!recorder.find(r.figure, r.counter, &f) || !recorder.find(r.baseline, r.counter, &b) ||
            b <= 0)
            continue;  // filtered out of this run
        if (!header) {
            std::printf("\nratios (facet / hand-written baseline, same run%s):\n",
                        facet::bench::smoke() ? "; --smoke: meaningless" : "");
            header = true;
        }
        std::printf("  %-58s %6.3f  (%s / %s, %s)\n", r.label.c_str(), f / b, r.figure.c_str(),
                    r.baseline.c_str(), r.counter.c_str());
    }
    return 0;
}
