// Library authoring speed (issue targets): learning an action from 3 example doodles of 300 samples
// each (§4.2.5: DTW mean, tokenization, pattern), target < 50 ms; checking every pair of a
// 30-action library for overlaps (§4.2.4: product automata, witnesses, intersection regexes, and
// prefix relations), target < 1 s; and the shadowing check smd-learn runs on every addition.
#include <smd/io.hpp>
#include <smd/recognition/authoring.hpp>
#include <smd/recognition/learn.hpp>
#include <smd/recognition/overlap.hpp>
#include <smd/recognition/synth.hpp>

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace smd::recognition;

std::vector<smd::Track> examples() {
    const Pattern pattern = Pattern::compile("(T_Y)+ (T_Y_N_Z)+ (T_N_Z)+ (T_N_Y)+ (T_X)+", "Backward Jump");
    std::vector<smd::Track> out;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        SynthParams params;
        params.human = true;
        params.seed = seed;
        ActionRequest request;
        request.duration = 300.0 / 90.0;  // round(duration · rate) = 300 samples at 90 Hz
        request.name = "Backward Jump";
        out.push_back(synthesize_action(pattern, request, params));
    }
    return out;
}

void BM_LearnThreeExamplesOf300(benchmark::State& state) {
    const std::vector<smd::Track> tracks = examples();
    for (auto _ : state) {
        LearnedAction learned = learn_action(tracks, 90.0);
        benchmark::DoNotOptimize(learned.pattern);
    }
    state.counters["samples"] = static_cast<double>(tracks[0].size());
}
BENCHMARK(BM_LearnThreeExamplesOf300)->Unit(benchmark::kMillisecond);

// The default library (28 actions) plus two learned-looking ones: 30 actions.
smd::Library thirty() {
    smd::Library library = smd::read_library(std::string(SMD_SOURCE_DIR) + "/data/actions/default.library.json");
    smd::ActionSpec a;
    a.name = "Zigzag";
    a.pattern = "T_X_Y* (T_X_Y|T_N_X_Y)+ (T_N_X_Y|T_X_Y)+ T_X_Y*";
    library.actions.push_back(a);
    a.name = "Circle";
    a.pattern = "T_X T_Y T_N_X T_N_Y";
    a.loop = true;
    library.actions.push_back(a);
    return library;
}

void BM_CheckAllPairs30(benchmark::State& state) {
    const smd::Library library = thirty();
    std::size_t findings = 0;
    for (auto _ : state) {
        const auto f = check_library(library);
        findings = f.size();
        benchmark::DoNotOptimize(findings);
    }
    state.counters["actions"] = static_cast<double>(library.actions.size());
    state.counters["findings"] = static_cast<double>(findings);
}
BENCHMARK(BM_CheckAllPairs30)->Unit(benchmark::kMillisecond);

void BM_PutActionInto30(benchmark::State& state) {
    smd::Library library = thirty();
    smd::ActionSpec added = library.actions.back();
    library.actions.pop_back();
    for (auto _ : state) {
        AuthoringResult r = put_action(library, added);
        benchmark::DoNotOptimize(r.findings);
    }
}
BENCHMARK(BM_PutActionInto30)->Unit(benchmark::kMillisecond);

} // namespace
