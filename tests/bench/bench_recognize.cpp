// smd-recognize's work split in two: reading the take (JSON) and recognizing it (Segmenter +
// Matcher with the bundled default library), on the thesis's main example repeated to about
// 17 minutes at 90 Hz. Recognition should cost a small fraction of reading.
#include <smd/io.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/recognition/synth.hpp>

#include <benchmark/benchmark.h>

#include <string>

namespace {

const std::string kRoot = SMD_SOURCE_DIR;

struct Fixture {
    smd::Library library = smd::read_library(kRoot + "/data/actions/default.library.json");
    smd::Take take;
    std::string text;
    Fixture() {
        smd::recognition::Script script =
            smd::recognition::parse_script(smd::read_text(kRoot + "/data/examples/main.script.json"), "main.script.json");
        auto& actions = script.tracks.front().actions;
        for (auto& action : actions) action.target.reset();  // absolute targets do not repeat
        const auto once = actions;
        for (int k = 1; k < 100; ++k) actions.insert(actions.end(), once.begin(), once.end());
        smd::recognition::SynthParams params;
        params.human = true;
        take = smd::recognition::synthesize_script(script, library, params);
        text = smd::format_take(take);
    }
};

const Fixture& fixture() {
    static const Fixture instance;
    return instance;
}

void BM_ReadLongTake(benchmark::State& state) {
    const Fixture& f = fixture();
    for (auto _ : state) benchmark::DoNotOptimize(smd::parse_take(f.text, "bench"));
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(f.take.tracks[0].size()));
}
BENCHMARK(BM_ReadLongTake)->Unit(benchmark::kMillisecond);

void BM_RecognizeLongTake(benchmark::State& state) {
    const Fixture& f = fixture();
    for (auto _ : state) benchmark::DoNotOptimize(smd::recognition::recognize(f.take, f.library));
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(f.take.tracks[0].size()));
}
BENCHMARK(BM_RecognizeLongTake)->Unit(benchmark::kMillisecond);

// The streaming path a live device takes: each sample pushed into the Segmenter, each token it
// emits pushed into the Matcher (no output formatting).
void BM_SegmenterMatcherStream(benchmark::State& state) {
    const Fixture& f = fixture();
    const smd::Track& track = f.take.tracks[0];
    smd::recognition::Segmenter segmenter(f.take.rate_hz);
    smd::recognition::Matcher matcher(f.library);
    std::size_t segments = 0;
    for (auto _ : state) {
        segmenter.reset();
        matcher.reset();
        for (const smd::Sample& sample : track.samples) {
            segmenter.push(sample);
            if (!segmenter.tokens().empty()) {
                for (const auto& event : segmenter.take_tokens()) matcher.push(event);
                segments += matcher.take_segments().size();
            }
        }
        segmenter.finish();
        for (const auto& event : segmenter.take_tokens()) matcher.push(event);
        matcher.finish();
        segments += matcher.take_segments().size();
    }
    benchmark::DoNotOptimize(segments);
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(track.size()));
}
BENCHMARK(BM_SegmenterMatcherStream)->Unit(benchmark::kMillisecond);

} // namespace
