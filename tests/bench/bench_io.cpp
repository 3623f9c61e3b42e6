// Throughput of the take reader and writer: a 4-track take of 16,384 samples each (about 3 minutes
// at 90 Hz), formatted once and parsed repeatedly.
#include <smd/io.hpp>
#include <smd/rotation.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

smd::Take make_take(std::size_t tracks, std::size_t samples) {
    smd::Take take;
    take.rate_hz = 90.0;
    for (std::size_t k = 0; k < tracks; ++k) {
        smd::Track track;
        track.id = "prop-" + std::to_string(k);
        for (std::size_t i = 0; i < samples; ++i) {
            const double t = static_cast<double>(i) / 90.0;
            track.samples.push_back({t, {std::sin(t), 1.0 + 0.1 * std::cos(3 * t), 0.2 * t},
                                     smd::quat_from_euler_zyx(0.1 * t, 0.2 * std::sin(t), 0.3 * t)});
        }
        take.tracks.push_back(std::move(track));
    }
    return take;
}

void BM_ParseTake(benchmark::State& state) {
    const std::string text = smd::format_take(make_take(4, 16384));
    for (auto _ : state) benchmark::DoNotOptimize(smd::parse_take(text, "bench"));
    state.SetItemsProcessed(state.iterations() * 4 * 16384);
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
    state.counters["samples"] = 4 * 16384;
}
BENCHMARK(BM_ParseTake)->Unit(benchmark::kMillisecond);

void BM_FormatTake(benchmark::State& state) {
    const smd::Take take = make_take(4, 16384);
    for (auto _ : state) benchmark::DoNotOptimize(smd::format_take(take));
    state.SetItemsProcessed(state.iterations() * 4 * 16384);
}
BENCHMARK(BM_FormatTake)->Unit(benchmark::kMillisecond);

void BM_ParseStream(benchmark::State& state) {
    const std::string text = smd::format_stream(make_take(2, 16384));
    for (auto _ : state) benchmark::DoNotOptimize(smd::parse_stream(text, "bench"));
    state.SetItemsProcessed(state.iterations() * 2 * 16384);
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseStream)->Unit(benchmark::kMillisecond);

} // namespace
