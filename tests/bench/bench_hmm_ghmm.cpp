// Baum–Welch speed against GHMM (Debian libghmm-dev), on the thesis's training-set shape: 840
// sequences × 512 frames, 6 left-to-right states (§4.4.2). GHMM has no diagonal multivariate
// emission (its multinormal always re-estimates a full covariance), so the comparisons that are fair
// are: 16 features with full covariances in both, and 1 feature (univariate: diagonal in both). Ours
// with diagonal covariances, the classifiers' configuration, is timed too. One iteration is one
// E-step and one M-step (ghmm_cmodel_baum_welch with max_iter 1 does exactly one
// sreestimate_one_step). Times are thread CPU time (the machine is shared). After the runs the
// figures, ns per frame·state and the ratios are printed.
//
// Cost model of our diagonal iteration, per frame and state (D features, N states, P predecessors
// of a state: 2 left-to-right, N ergodic), with the scaled recursions e_step runs (hmm.cpp):
//   emission    D × (sub, mul, mul-add), then exp(log b − frame max)   3D + 1 flops + 1 exp
//   forward     P mul-adds, × b, the frame's sum, × 1/s               2P + 3 flops
//   backward    w = b β / s (2 mul), P mul-adds for β                 2P + 2 flops
//   γ and ξ     α β (1 mul), α a w per successor (P mul-adds)         2P + 1 flops
//   statistics  D × (sub, mul-add, mul, mul-add) for Σγ(x−μ), Σγ(x−μ)²   5D flops
// ≈ 8D + 6P + 7 flops and 1 exp: D = 16, P = 2 → ~147 flops and 1 exp per frame·state (the log of
// the frame's scale is per frame, not per state). In log space (the fallback for sequences the
// scaling cannot serve) the same iteration pays P + 5 exp/log per frame·state instead of 1 — at
// ~15–25 ns each in glibc on scalar doubles, most of its time.
// With full covariances the emission is a triangular solve (D² / 2 mul-adds) and the statistics a
// D × D outer product (D² mul-adds): ~1.5 D² flops. Peak here is taken as the baseline x86-64 build
// (SSE2, no FMA: one 2-wide add and one 2-wide mul per cycle, 4 flops/cycle), which the project
// compiles for; the fraction of peak printed is flops / (ns × GHz × 4), with the clock read from
// /proc/cpuinfo.
//
// A full GHMM iteration on the whole shape is timed when a trial on 1/16 of the sequences says it
// takes under 60 s; otherwise it is timed on that fraction and scaled (the cost is linear in the
// number of sequences), and the output says so.

#include <smd/laban/hmm.hpp>

#include <benchmark/benchmark.h>

extern "C" {
#include <ghmm/ghmm.h>
#include <ghmm/smodel.h>
#include <ghmm/sreestimate.h>
}

#include "../support/ghmm_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <time.h>

// The clapack_* entry points Debian's libghmm1 needs come from tests/support/ghmm_clapack.cpp; our
// models and data become GHMM's through tests/support/ghmm_bridge.hpp.
using smd::test::GhmmModel;
using smd::test::GhmmSequences;

namespace {

using namespace smd::laban;

constexpr std::size_t kSequences = 840, kFrames = 512, kStates = 6;

void require(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "bench_hmm_ghmm: %s failed\n", what);
        std::abort();
    }
}

// Sampled from a random left-to-right model, as bench_hmm.cpp's training set.
std::vector<Sequence> make_data(std::size_t sequences, std::size_t features) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> z(0.0, 1.0);
    std::uniform_real_distribution<double> mean(-2.0, 2.0), u(0.0, 1.0);
    std::vector<double> means(kStates * features);
    for (double& m : means)
        m = mean(rng);
    std::vector<Sequence> out;
    for (std::size_t k = 0; k < sequences; ++k) {
        Sequence s{kFrames, features, {}};
        s.values.reserve(kFrames * features);
        std::size_t state = 0;
        for (std::size_t t = 0; t < kFrames; ++t) {
            if (state + 1 < kStates && u(rng) < double(kStates) / kFrames) ++state;
            for (std::size_t d = 0; d < features; ++d)
                s.values.push_back(means[state * features + d] + z(rng));
        }
        out.push_back(std::move(s));
    }
    return out;
}

const std::vector<Sequence>& data16() {
    static const std::vector<Sequence> d = make_data(kSequences, 16);
    return d;
}
const std::vector<Sequence>& data1() {
    static const std::vector<Sequence> d = make_data(kSequences, 1);
    return d;
}

// Thread CPU time: the machine is shared, and wall time would count other processes' turns.
double cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Figure {
    double seconds = 0.0; // per iteration, on the whole shape
    std::string note;
};
std::map<std::string, Figure>& figures() {
    static std::map<std::string, Figure> f;
    return f;
}

double seconds_since(double t0) { return cpu_seconds() - t0; }

void ours(benchmark::State& state, const std::vector<Sequence>& data, Covariance covariance, const char* key) {
    GaussianHmm model = initialize(data, kStates, Topology::left_right, {covariance, 1e-6});
    double total = 0.0;
    std::size_t runs = 0;
    for (auto _ : state) {
        const double t0 = cpu_seconds();
        const Statistics st = e_step(model, data);
        model = m_step(model, st, 1e-6);
        benchmark::DoNotOptimize(model.means.data());
        const double seconds = seconds_since(t0);
        state.SetIterationTime(seconds);
        total += seconds;
        ++runs;
    }
    figures()[key] = {total / static_cast<double>(runs), ""};
    state.counters["ns/frame·state"] =
        total / static_cast<double>(runs) * 1e9 / double(data.size() * kFrames * kStates);
}

// One GHMM iteration on `count` sequences; seconds.
double ghmm_iteration(const std::vector<Sequence>& data, std::size_t count, const GaussianHmm& init) {
    GhmmModel model(init);
    GhmmSequences sequences(data, count);
    double log_p = 0.0;
    ghmm_cmodel_baum_welch_context context{model.p, sequences.p, &log_p, 0.0, 1};
    const double t0 = cpu_seconds();
    require(ghmm_cmodel_baum_welch(&context) == 0, "ghmm_cmodel_baum_welch");
    return seconds_since(t0);
}

void theirs(benchmark::State& state, const std::vector<Sequence>& data, const char* key) {
    const GaussianHmm init = initialize(data, kStates, Topology::left_right, {});
    // A trial on 1/16 decides whether the whole shape fits in a minute.
    const std::size_t part = data.size() / 16;
    const double trial = ghmm_iteration(data, part, init) * 16.0;
    const std::size_t count = trial > 60.0 ? part : data.size();
    double total = 0.0;
    std::size_t runs = 0;
    for (auto _ : state) {
        const double seconds = ghmm_iteration(data, count, init) * double(data.size()) / double(count);
        state.SetIterationTime(seconds);
        total += seconds;
        ++runs;
    }
    Figure f{total / static_cast<double>(runs), ""};
    if (count != data.size())
        f.note = "timed on " + std::to_string(count) + " of " + std::to_string(data.size()) + " sequences, scaled";
    figures()[key] = f;
    state.counters["ns/frame·state"] = f.seconds * 1e9 / double(data.size() * kFrames * kStates);
}

void BM_Ours_Diag16(benchmark::State& s) { ours(s, data16(), Covariance::diag, "ours diag D=16"); }
void BM_Ours_Full16(benchmark::State& s) { ours(s, data16(), Covariance::full, "ours full D=16"); }
void BM_Ghmm_Full16(benchmark::State& s) { theirs(s, data16(), "ghmm full D=16"); }
void BM_Ours_1D(benchmark::State& s) { ours(s, data1(), Covariance::diag, "ours D=1"); }
void BM_Ghmm_1D(benchmark::State& s) { theirs(s, data1(), "ghmm D=1"); }
BENCHMARK(BM_Ours_Diag16)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseManualTime();
BENCHMARK(BM_Ours_Full16)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseManualTime();
BENCHMARK(BM_Ghmm_Full16)->Unit(benchmark::kMillisecond)->Iterations(2)->UseManualTime();
BENCHMARK(BM_Ours_1D)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseManualTime();
BENCHMARK(BM_Ghmm_1D)->Unit(benchmark::kMillisecond)->Iterations(3)->UseManualTime();

double clock_ghz() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("cpu MHz", 0) == 0) return std::atof(line.substr(line.find(':') + 1).c_str()) / 1000.0;
    return 0.0;
}

void summary() {
    auto& f = figures();
    const double frame_states = double(kSequences * kFrames * kStates);
    const double ghz = clock_ghz();
    std::printf("\nOne Baum–Welch iteration, %zu sequences × %zu frames, %zu left-to-right states:\n", kSequences,
                kFrames, kStates);
    for (const auto& [name, figure] : f) {
        const double ns = figure.seconds * 1e9 / frame_states;
        std::printf("  %-16s %10.1f ms  %8.1f ns per frame·state%s%s\n", name.c_str(), figure.seconds * 1e3, ns,
                    figure.note.empty() ? "" : "  (", figure.note.empty() ? "" : (figure.note + ")").c_str());
    }
    auto ratio = [&](const char* a, const char* b) {
        if (f.count(a) && f.count(b)) std::printf("  GHMM / ours, %s: %.1f×\n", b, f[a].seconds / f[b].seconds);
    };
    ratio("ghmm full D=16", "ours full D=16");
    ratio("ghmm D=1", "ours D=1");
    // The target: our diagonal iteration (the classifiers') against GHMM's on the same data,
    // which is its full-covariance one, since GHMM has no diagonal multivariate emission.
    ratio("ghmm full D=16", "ours diag D=16");
    if (f.count("ours diag D=16") && ghz > 0.0) {
        constexpr double flops = 8.0 * 16 + 6.0 * 2 + 7.0; // the cost model above, D = 16, P = 2
        const double ns = f["ours diag D=16"].seconds * 1e9 / frame_states;
        std::printf("  ours diag D=16: ~%.0f flops + 1 exp per frame·state in %.1f ns = %.0f cycles at %.2f GHz;\n"
                    "    the flops alone would take %.0f cycles at a 4 flops/cycle peak (%.0f%% of the time)\n",
                    flops, ns, ns * ghz, ghz, flops / 4.0, 100.0 * flops / 4.0 / (ns * ghz));
        if (f.count("ours D=1") && f["ours D=1"].seconds < f["ours diag D=16"].seconds) { // else too noisy to split
            const double ns1 = f["ours D=1"].seconds * 1e9 / frame_states;
            std::printf("    D = 1 costs %.1f ns: the lattice (exp, forward, backward, γ, ξ) is most of it, the\n"
                        "    15 further features' emission and statistics %.1f ns\n",
                        ns1, ns - ns1);
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    summary();
    return 0;
}
