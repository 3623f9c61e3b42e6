// Ingestion cost and latency of the recorder (issue target: 4 tracks at 1 kHz under 5% of one core,
// under 1 ms from arrival to journal). BM_Ingest4x1kHz: one iteration is one second of capture —
// 4000 smd-stream/1 lines, one a datagram (the worst case), parsed, routed and journalled with a
// write(2) each; core_pct is the CPU time of that second in the recording thread (the journal's
// fdatasyncs run on their own thread, a few a second).
// BM_LiveUdp4x1kHz: the real thing for one second — a sender thread pacing 4 × 1000 datagrams a
// second to 127.0.0.1, smd::devices::record() receiving them into a journal; core_pct is the
// recording thread's CPU time, latency_us the mean and max from a batch's arrival (recv) to its
// write to the journal returning.
#include <smd/devices/recorder.hpp>
#include <smd/devices/stream_parser.hpp>
#include <smd/io.hpp>

#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace smd::devices;

constexpr int kTracks = 4;
constexpr int kRate = 1000;

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string line(int track, int i) {
    smd::Sample s;
    s.t = static_cast<double>(i) / kRate + 1e-5 * track;
    s.p = {0.3 * std::sin(s.t), 1.0 + 0.1 * std::cos(3.0 * s.t), 0.2 * s.t};
    s.q = glm::angleAxis(0.5 * s.t, glm::dvec3(0.0, 1.0, 0.0));
    std::string text = smd::format_stream_record("tracker-" + std::to_string(track), s);
    text.pop_back(); // a datagram's last line needs no '\n'
    return text;
}

std::string scratch_journal(const char* name) {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()) + ".smd.jsonl");
    std::filesystem::remove(path);
    return path.string();
}

// A device that is a UDP socket's parser without the socket: the bench feeds it datagrams.
class FedDevice final : public Device {
public:
    FedDevice() : Device("fed"), m_parser("fed") {}
    std::string describe() const override { return "fed"; }
    void feed(std::string_view datagram, std::vector<DeviceSample>& out) {
        const Clock::time_point now = Clock::now();
        m_parser.push(datagram, now, out);
        m_parser.finish(now, out);
        if (m_tracks.size() != m_parser.tracks().size()) m_tracks = m_parser.tracks();
    }

protected:
    void on_start(Clock::time_point) override {}
    bool on_read(std::vector<DeviceSample>&, Clock::time_point) override { return true; }

private:
    StreamParser m_parser;
};

void BM_Ingest4x1kHz(benchmark::State& state) {
    std::vector<std::string> second;
    for (int i = 0; i < kRate; ++i)
        for (int k = 0; k < kTracks; ++k)
            second.push_back(line(k, i));
    double cpu = 0.0;
    std::uint64_t seconds = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const std::string path = scratch_journal("bench-ingest");
        DeviceSet devices;
        auto owned = std::make_unique<FedDevice>();
        FedDevice& device = *owned;
        devices.add(std::move(owned));
        devices.start();
        RecorderOptions options;
        options.journal_path = path;
        Recorder recorder(options);
        std::vector<DeviceSample> batch;
        state.ResumeTiming();
        const double before = thread_cpu_seconds();
        for (std::size_t n = 0; n < second.size(); ++n) {
            batch.clear();
            device.feed(second[n], batch);
            recorder.push(devices, batch);
        }
        cpu += thread_cpu_seconds() - before;
        ++seconds;
        state.PauseTiming();
        recorder.remove_journal();
        state.ResumeTiming();
    }
    state.counters["core_pct"] = 100.0 * cpu / static_cast<double>(seconds);
    state.counters["samples_per_s"] = kTracks * kRate;
    state.SetItemsProcessed(state.iterations() * kTracks * kRate);
}
BENCHMARK(BM_Ingest4x1kHz)->Unit(benchmark::kMillisecond);

void BM_LiveUdp4x1kHz(benchmark::State& state) {
    double cpu = 0.0, latency_total = 0.0, latency_max = 0.0;
    std::uint64_t batches = 0, samples = 0, runs = 0;
    for (auto _ : state) {
        const std::string path = scratch_journal("bench-live");
        DeviceSet devices;
        devices.add(open_device("udp:127.0.0.1:0"));
        const std::uint16_t port = bound_port(devices[0]);
        RecorderOptions options;
        options.journal_path = path;
        Recorder recorder(options);
        RecordOptions run;
        run.duration = std::chrono::milliseconds(1100);
        std::thread sender([port] {
            const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
            sockaddr_in to{};
            to.sin_family = AF_INET;
            to.sin_port = htons(port);
            to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            const Clock::time_point start = Clock::now();
            for (int i = 0; i < kRate; ++i) {
                std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * i));
                for (int k = 0; k < kTracks; ++k) {
                    const std::string datagram = line(k, i);
                    ::sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                             sizeof to);
                }
            }
            ::close(fd);
        });
        const double before = thread_cpu_seconds();
        record(devices, recorder, run);
        cpu += thread_cpu_seconds() - before;
        sender.join();
        const JournalLatency& latency = recorder.latency();
        batches += latency.batches;
        latency_total += std::chrono::duration<double, std::micro>(latency.total).count();
        latency_max = std::max(latency_max, std::chrono::duration<double, std::micro>(latency.max).count());
        samples += recorder.samples();
        ++runs;
        recorder.remove_journal();
    }
    // The recording lasts 1.1 s: CPU per second of capture.
    state.counters["core_pct"] = 100.0 * cpu / (1.1 * static_cast<double>(runs));
    state.counters["latency_mean_us"] = batches > 0 ? latency_total / static_cast<double>(batches) : 0.0;
    state.counters["latency_max_us"] = latency_max;
    state.counters["received"] = static_cast<double>(samples) / static_cast<double>(runs);
}
BENCHMARK(BM_LiveUdp4x1kHz)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace
