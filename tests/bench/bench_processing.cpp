// Throughput of the trajectory processing of thesis §4.1.1 and §4.3 on a 16k-sample track (about three
// minutes at 90 Hz): Laplacian and Savitzky–Golay smoothing, orientation smoothing, resampling and
// compute_kinematics. Items are samples, so items/s reads as samples processed per second.
#include <smd/kinematics.hpp>
#include <smd/moving_frame.hpp>
#include <smd/resample.hpp>
#include <smd/smoothing.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>

#include <glm/gtc/quaternion.hpp>

namespace {

constexpr std::size_t kSamples = 16384;
constexpr double kRate = 90.0;

// A doodle-like track: a wandering curve with a little sensor noise and irregular time stamps.
const smd::Track& bench_track() {
    static const smd::Track track = [] {
        smd::Track out;
        out.id = "bench";
        std::mt19937_64 rng(1234);
        std::normal_distribution<double> noise(0.0, 1e-3);
        std::uniform_real_distribution<double> jitter(-0.2, 0.2);
        out.samples.reserve(kSamples);
        for (std::size_t i = 0; i < kSamples; ++i) {
            const double t = (static_cast<double>(i) + jitter(rng)) / kRate;
            const glm::dvec3 p(std::sin(0.7 * t) + 0.3 * std::cos(2.3 * t), 0.2 * std::sin(1.1 * t),
                               std::cos(0.5 * t) + noise(rng));
            const glm::dquat q = glm::angleAxis(0.9 * t, glm::dvec3(0.0, 1.0, 0.0)) *
                                 glm::angleAxis(0.4 * std::sin(1.7 * t), glm::dvec3(1.0, 0.0, 0.0));
            out.samples.push_back(smd::Sample{t, p, q});
        }
        return out;
    }();
    return track;
}

void set_items(benchmark::State& state) {
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(kSamples));
}

void BM_SmoothLaplacian(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) benchmark::DoNotOptimize(smd::smooth_laplacian(track));
    set_items(state);
}
BENCHMARK(BM_SmoothLaplacian)->Unit(benchmark::kMicrosecond);

void BM_SmoothSavitzkyGolay(benchmark::State& state) {
    const smd::Track& track = bench_track();
    const smd::SavitzkyGolayParams params{static_cast<int>(state.range(0)), 3};
    for (auto _ : state) benchmark::DoNotOptimize(smd::smooth_savitzky_golay(track, params));
    set_items(state);
}
BENCHMARK(BM_SmoothSavitzkyGolay)->Arg(9)->Arg(31)->Unit(benchmark::kMicrosecond);

void BM_SmoothOrientations(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) benchmark::DoNotOptimize(smd::smooth_orientations(track));
    set_items(state);
}
BENCHMARK(BM_SmoothOrientations)->Unit(benchmark::kMicrosecond);

void BM_ResampleRate(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) benchmark::DoNotOptimize(smd::resample_rate(track, kRate));
    set_items(state);
}
BENCHMARK(BM_ResampleRate)->Unit(benchmark::kMicrosecond);

void BM_ResampleCount(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) benchmark::DoNotOptimize(smd::resample_count(track, kSamples));
    set_items(state);
}
BENCHMARK(BM_ResampleCount)->Unit(benchmark::kMicrosecond);

void BM_LocalVelocities(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) {
        benchmark::DoNotOptimize(smd::local_linear_velocity(track));
        benchmark::DoNotOptimize(smd::local_angular_velocity(track));
    }
    set_items(state);
}
BENCHMARK(BM_LocalVelocities)->Unit(benchmark::kMicrosecond);

void BM_ComputeKinematics(benchmark::State& state) {
    const smd::Track& track = bench_track();
    for (auto _ : state) benchmark::DoNotOptimize(smd::compute_kinematics(track));
    set_items(state);
}
BENCHMARK(BM_ComputeKinematics)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
