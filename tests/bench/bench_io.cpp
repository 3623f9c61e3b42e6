// Throughput of the take reader and writer: a 4-track take of 16,384 samples each (about 3 minutes
// at 90 Hz), formatted once and parsed repeatedly; and a 550,000-sample take (about 1 h 40 min at
// 90 Hz, rows of 6-decimal numbers like a device writes, ~47 MB) read from a file side by side with
// reading its raw bytes, the bar of docs/reading.md (the reader within 3x of the raw read).
#include <smd/io.hpp>
#include <smd/rotation.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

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

// One file for the large-take benchmarks, written once per run in the system's temp folder.
const std::string& large_take_file() {
    static const std::string path = [] {
        const std::string file =
            (std::filesystem::temp_directory_path() / ("smd-bench-large-" + std::to_string(::getpid()) + ".smd.json"))
                .string();
        std::ofstream out(file, std::ios::binary);
        out << "{\"format\": \"smd-take/1\", \"rate_hz\": 90, \"units\": \"m\", \"tracks\": [{\"id\": \"hero\", \"samples\": [\n";
        char row[256];
        for (std::size_t i = 0; i < 550000; ++i) {
            const double t = static_cast<double>(i) / 90.0;
            const glm::dquat q = smd::quat_from_euler_zyx(0.1 * t, 0.2 * std::sin(t), 0.3 * std::cos(0.7 * t));
            const int n = std::snprintf(row, sizeof row, "%s[%.4f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f]",
                                        i == 0 ? "" : ",\n", t, std::sin(t), 1.0 + 0.1 * std::cos(3 * t),
                                        0.2 * std::sin(0.1 * t), q.w, q.x, q.y, q.z);
            out.write(row, n);
        }
        out << "\n]}]}\n";
        std::atexit([] { std::filesystem::remove(large_take_file()); });
        return file;
    }();
    return path;
}

void BM_LargeTakeRawRead(benchmark::State& state) {
    const std::string& path = large_take_file();
    std::vector<char> buffer(std::size_t{1} << 20);
    std::int64_t bytes = 0;
    for (auto _ : state) {
        const int fd = ::open(path.c_str(), O_RDONLY);
        ssize_t got = 0;
        while ((got = ::read(fd, buffer.data(), buffer.size())) > 0)
            bytes += got;
        ::close(fd);
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(bytes);
}
BENCHMARK(BM_LargeTakeRawRead)->Unit(benchmark::kMillisecond);

void BM_LargeTakeReadText(benchmark::State& state) {
    const std::string& path = large_take_file();
    for (auto _ : state) benchmark::DoNotOptimize(smd::read_text(path));
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(std::filesystem::file_size(path)));
}
BENCHMARK(BM_LargeTakeReadText)->Unit(benchmark::kMillisecond);

void BM_LargeTakeRead(benchmark::State& state) {
    const std::string& path = large_take_file();
    for (auto _ : state) benchmark::DoNotOptimize(smd::read_take(path));
    state.SetItemsProcessed(state.iterations() * 550000);
    state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(std::filesystem::file_size(path)));
}
BENCHMARK(BM_LargeTakeRead)->Unit(benchmark::kMillisecond);

} // namespace
