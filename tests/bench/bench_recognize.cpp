// smd-recognize's work split in two: reading the take (JSON) and recognizing it (Segmenter +
// Matcher with the bundled default library; target ≥ 5 M samples/s on one core for the streaming path), on the thesis's main example repeated to about
// 17 minutes at 90 Hz. Recognition should cost a small fraction of reading.
#include <smd/io.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/recognition/synth.hpp>
#include <smd/recognition/templates.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <exception>
#include <string>
#include <vector>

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
// emits pushed into the Matcher (no output formatting). Arg 0: the global parse (the default);
// 1: the thesis's longest match.
std::size_t stream_track(smd::recognition::Segmenter& segmenter, smd::recognition::Matcher& matcher,
                         const smd::Track& track) {
    std::size_t segments = 0;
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
    return segments + matcher.take_segments().size();
}

smd::recognition::MatcherParams mode_of(const benchmark::State& state) {
    smd::recognition::MatcherParams params;
    params.mode = state.range(0) == 0 ? smd::recognition::MatchMode::global : smd::recognition::MatchMode::greedy;
    return params;
}

void BM_SegmenterMatcherStream(benchmark::State& state) {
    const Fixture& f = fixture();
    const smd::Track& track = f.take.tracks[0];
    smd::recognition::Segmenter segmenter(f.take.rate_hz);
    smd::recognition::Matcher matcher(f.library, mode_of(state));
    std::size_t segments = 0;
    for (auto _ : state) segments += stream_track(segmenter, matcher, track);
    benchmark::DoNotOptimize(segments);
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(track.size()));
}
BENCHMARK(BM_SegmenterMatcherStream)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same on the 30 human-like doodles without pauses of ../shared/data/doodles/no-pauses (the
// parse's hardest case: decisions wait for agreement, not for a pause), when present.
void BM_SegmenterMatcherDoodles(benchmark::State& state) {
    const Fixture& f = fixture();
    std::vector<smd::Take> takes;
    for (int k = 0; k < 30; ++k) {
        const std::string path = kRoot + "/../shared/data/doodles/no-pauses/doodle_" + (k < 10 ? "00" : "0") +
                                 std::to_string(k) + ".smd.json";
        try {
            takes.push_back(smd::read_take(path));
        } catch (const std::exception&) {
            break;
        }
    }
    if (takes.empty()) {
        state.SkipWithError("../shared/data/doodles/no-pauses is not present");
        return;
    }
    smd::recognition::Segmenter segmenter(takes.front().rate_hz);
    smd::recognition::Matcher matcher(f.library, mode_of(state));
    std::size_t segments = 0, samples = 0;
    for (auto _ : state)
        for (const smd::Take& take : takes) {
            segments += stream_track(segmenter, matcher, take.tracks[0]);
            samples += take.tracks[0].size();
        }
    benchmark::DoNotOptimize(segments);
    state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}
BENCHMARK(BM_SegmenterMatcherDoodles)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);


} // namespace

// The template check's unit of work: one segment's path against one template (32 points, DTW in a
// 20 % band, then up to 4 rounds of bounded rotation alignment and DTW). A segment of a library of 26 learned
// actions with 3 templates each costs 78 of these.
void BM_TemplateDistance(benchmark::State& state) {
    smd::Track a, b;
    for (int i = 0; i < 200; ++i) {
        const double t = i / 90.0, u = 6.0 * t;
        a.samples.push_back(smd::Sample{t, glm::dvec3(std::cos(u), std::sin(2.0 * u), 0.1 * u), glm::dquat(1, 0, 0, 0)});
        b.samples.push_back(
            smd::Sample{t, glm::dvec3(std::cos(u + 0.3), std::sin(2.0 * u), 0.12 * u), glm::dquat(1, 0, 0, 0)});
    }
    const auto pa = smd::recognition::template_path(a, 0, a.size() - 1);
    const auto pb = smd::recognition::template_path(b, 0, b.size() - 1);
    double d = 0.0;
    for (auto _ : state) {
        d = smd::recognition::template_distance(*pa, *pb);
        benchmark::DoNotOptimize(d);
    }
    state.counters["distance"] = d;
    state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TemplateDistance)->Unit(benchmark::kMicrosecond);
