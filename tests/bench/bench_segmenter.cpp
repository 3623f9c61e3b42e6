// Throughput of the Segmenter (thesis §4.2.2) on a 16k-sample doodle (three minutes at 90 Hz) of
// straight strokes, turns and pauses with a little tracker noise: the batch function, the streaming
// class (reused through reset(), the live-device path), with Laplacian pre-smoothing in the stream,
// and per-sample classify() alone. Items are samples; the target is ≥ 10 M samples/s on one core.
#include <smd/recognition/segmenter.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace {

constexpr std::size_t kSamples = 16384;
constexpr double kRate = 90.0;

// Alternating 0.6 s strokes (translations or turns in random local directions) and 0.3 s pauses.
const smd::Track& bench_track() {
    static const smd::Track track = [] {
        smd::Track out;
        out.id = "bench";
        std::mt19937_64 rng(1234);
        std::normal_distribution<double> normal(0.0, 1.0);
        glm::dvec3 p(0.0, 1.0, 0.0);
        glm::dquat q(1.0, 0.0, 0.0, 0.0);
        glm::dvec3 dir(0.0, 0.0, 1.0);
        bool turn = false;
        const std::size_t stroke = 54, pause = 27;
        for (std::size_t i = 0; i < kSamples; ++i) {
            const std::size_t phase = i % (stroke + pause);
            if (phase == 0) {
                dir = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
                turn = normal(rng) > 0.3;
            }
            if (phase < stroke) {
                const double tau = (static_cast<double>(phase) + 0.5) / static_cast<double>(stroke);
                const double speed = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);  // min-jerk profile
                if (turn)
                    q = glm::normalize(q * glm::angleAxis(2.5 * speed / kRate, dir));
                else
                    p += q * (dir * (0.4 * speed / kRate));
            }
            const glm::dvec3 jitter = 1e-4 * glm::dvec3(normal(rng), normal(rng), normal(rng));
            out.samples.push_back(smd::Sample{static_cast<double>(i) / kRate, p + jitter, q});
        }
        return out;
    }();
    return track;
}

void set_items(benchmark::State& state) {
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(kSamples));
}

void BM_SegmentBatch(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) benchmark::DoNotOptimize(smd::recognition::segment(track, kRate));
    set_items(state);
}
BENCHMARK(BM_SegmentBatch)->Unit(benchmark::kMicrosecond);

void BM_SegmenterStream(benchmark::State& state) {
    const smd::Track& track = bench_track();
    smd::recognition::SegmenterParams params;
    params.smooth = state.range(0) > 0;
    params.smoothing.iterations = static_cast<int>(state.range(0));
    smd::recognition::Segmenter segmenter(kRate, params);
    std::size_t tokens = 0;
    for (auto _ : state) {
        segmenter.reset();
        for (const smd::Sample& s : track.samples) segmenter.push(s);
        segmenter.finish();
        tokens = segmenter.tokens().size();
        benchmark::DoNotOptimize(tokens);
    }
    state.counters["tokens"] = static_cast<double>(tokens);
    set_items(state);
}
BENCHMARK(BM_SegmenterStream)->Arg(0)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_Classify(benchmark::State& state) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<glm::dvec3> v(kSamples), w(kSamples);
    for (std::size_t i = 0; i < kSamples; ++i) {
        v[i] = glm::dvec3(normal(rng), normal(rng), normal(rng));
        w[i] = glm::dvec3(normal(rng), normal(rng), normal(rng));
    }
    const smd::recognition::Thresholds th;
    for (auto _ : state) {
        unsigned sum = 0;
        for (std::size_t i = 0; i < kSamples; ++i) sum += smd::recognition::classify(v[i], w[i], th);
        benchmark::DoNotOptimize(sum);
    }
    set_items(state);
}
BENCHMARK(BM_Classify)->Unit(benchmark::kMicrosecond);

} // namespace
