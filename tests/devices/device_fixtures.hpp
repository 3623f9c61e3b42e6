#pragma once
// Shared by the device tests: random takes whose numbers use all 17 digits, exact comparison of
// samples, and a scripted device for the recorder's rules.
#include <smd/devices/device.hpp>
#include <smd/devices/device_set.hpp>
#include <smd/devices/recorder.hpp>
#include <smd/take.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace smd::devices::test {

// `tracks` tracks of `n` samples at `rate_hz`, times k / rate (+ a jitter), random poses.
inline Take random_take(std::uint64_t seed, std::size_t tracks, std::size_t n, double rate_hz) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> pos(-2.0, 2.0), jitter(0.0, 0.2 / rate_hz);
    Take take;
    take.rate_hz = rate_hz;
    take.device = "test-device";
    for (std::size_t k = 0; k < tracks; ++k) {
        Track track;
        track.id = "prop-" + std::to_string(k);
        track.character = k == 0 ? "knight" : "";
        for (std::size_t i = 0; i < n; ++i) {
            Sample s;
            s.t = static_cast<double>(i) / rate_hz + jitter(rng);
            s.p = {pos(rng), pos(rng), pos(rng)};
            s.q = smd::test::random_rotation(rng);
            track.samples.push_back(s);
        }
        take.tracks.push_back(std::move(track));
    }
    return take;
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline bool same_sample(const Sample& a, const Sample& b) {
    return same_bits(a.t, b.t) && same_bits(a.p.x, b.p.x) && same_bits(a.p.y, b.p.y) && same_bits(a.p.z, b.p.z) &&
           same_bits(a.q.w, b.q.w) && same_bits(a.q.x, b.q.x) && same_bits(a.q.y, b.q.y) && same_bits(a.q.z, b.q.z);
}

// Every track of `expected` is in `got` with the same id and bit-identical samples.
inline void require_same_samples(const Take& got, const Take& expected) {
    REQUIRE(got.tracks.size() == expected.tracks.size());
    for (const Track& e : expected.tracks) {
        const Track* g = got.find(e.id);
        INFO("track " << e.id);
        REQUIRE(g != nullptr);
        REQUIRE(g->samples.size() == e.samples.size());
        for (std::size_t i = 0; i < e.samples.size(); ++i) {
            INFO("sample " << i);
            REQUIRE(same_sample(g->samples[i], e.samples[i]));
        }
    }
}

// A device that delivers a script of samples, one batch per read, then ends (or fails).
class ScriptedDevice final : public Device {
public:
    ScriptedDevice(std::vector<TrackInfo> tracks, std::vector<std::vector<DeviceSample>> batches, double rate_hz = 0.0,
                   std::string failure = {})
        : Device("scripted"), m_batches(std::move(batches)), m_failure(std::move(failure)) {
        m_tracks = std::move(tracks);
        m_nominal_rate_hz = rate_hz;
    }
    std::string describe() const override { return "scripted"; }
    Clock::time_point next_due() const noexcept override { return Clock::time_point::min(); }

protected:
    void on_start(Clock::time_point) override {}
    bool on_read(std::vector<DeviceSample>& out, Clock::time_point now) override {
        if (m_next == m_batches.size()) {
            if (!m_failure.empty()) throw Error(m_failure);
            return false;
        }
        for (DeviceSample s : m_batches[m_next++]) {
            s.arrival = now;
            out.push_back(s);
        }
        return true;
    }

private:
    std::vector<std::vector<DeviceSample>> m_batches;
    std::size_t m_next = 0;
    std::string m_failure;
};

inline DeviceSample at(std::uint32_t track, double t) {
    DeviceSample s;
    s.track = track;
    s.sample.t = t;
    return s;
}

// A datagram of any bytes to 127.0.0.1:`port`, from a plain socket.
inline void send_raw(std::uint16_t port, const std::string& bytes) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    REQUIRE(fd >= 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const ssize_t sent = ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    ::close(fd);
    REQUIRE(sent == static_cast<ssize_t>(bytes.size()));
}

// Receives from the first device until `samples` samples and `malformed` malformed inputs arrived,
// or a 5 s deadline; then 50 ms more, so that anything else that arrives is seen.
inline std::vector<DeviceSample> receive(DeviceSet& devices, std::size_t samples, std::uint64_t malformed = 0) {
    std::vector<DeviceSample> all;
    const Clock::time_point bound = Clock::now() + std::chrono::seconds(5);
    while ((all.size() < samples || devices[0].counters().malformed_lines < malformed) && Clock::now() < bound)
        devices.wait(all, bound);
    devices.wait(all, Clock::now() + std::chrono::milliseconds(50));
    return all;
}

// Runs record() on the stdin device with `text` on standard input (written by a child process, so
// that a pipe's 64 KiB cannot block the test), bounded by 5 s.
inline RecordOutcome record_stdin(const std::string& text, DeviceSet& devices, Recorder& recorder) {
    int pipe_fds[2];
    REQUIRE(::pipe(pipe_fds) == 0);
    const int saved = ::dup(STDIN_FILENO);
    REQUIRE(::dup2(pipe_fds[0], STDIN_FILENO) == STDIN_FILENO);
    ::close(pipe_fds[0]);
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(STDIN_FILENO);
        std::size_t done = 0;
        while (done < text.size()) {
            const ssize_t n = ::write(pipe_fds[1], text.data() + done, text.size() - done);
            if (n <= 0) ::_exit(1);
            done += static_cast<std::size_t>(n);
        }
        ::_exit(0);
    }
    ::close(pipe_fds[1]);
    devices.add(open_device("stdin"));
    RecordOptions run;
    run.duration = std::chrono::seconds(5);
    RecordOutcome outcome = record(devices, recorder, run);
    ::dup2(saved, STDIN_FILENO);
    ::close(saved);
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
    return outcome;
}

} // namespace smd::devices::test
