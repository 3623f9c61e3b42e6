// The replay driver (replay:FILE): a take (smd-take/1, read whole at open) or a capture
// (smd-stream/1, read incrementally as it plays, so that long captures start at once and a bad line
// deep in a file ends the replay there, with what came before delivered). The sample stamped t is
// due at origin + t / speed; speed 0 delivers as fast as the reader takes them. The same player
// plays a take held in memory (play_take): imports such as survive-rec: convert, then play here.
// A sample falls due at most kMaxReplaySeconds (7 days) after the start: a later one (a time stamp
// of 1e300, or of an epoch clock, or a --speed of 1e-9) is a located error at the sample, so that no
// due time overflows the clock and a typo cannot make a recording wait for ever
// (docs/reading.md#limits).
#include "drivers.hpp"

#include <smd/devices/stream_parser.hpp>
#include <smd/io.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include <fcntl.h>
#include <unistd.h>

namespace smd::devices::detail {

namespace {

constexpr std::size_t kChunk = 1 << 16;
constexpr std::size_t kFastBatch = 4096; // at speed 0, per read(), so the recorder stays responsive
constexpr double kMaxReplaySeconds = 7.0 * 24 * 3600;

// The largest sample time a replay at `speed` accepts, and why, for messages ("t = 1e+300 s " + why).
double max_time(double speed) noexcept {
    return speed == 0.0 ? std::numeric_limits<double>::infinity() : kMaxReplaySeconds * speed;
}
std::string max_time_why(double speed) {
    return "would fall due more than 7 days (" + std::to_string(static_cast<long long>(kMaxReplaySeconds)) +
           " s) after the replay starts" + (speed == 1.0 ? std::string() : " at speed " + json::number(speed));
}

double checked_speed(const std::string& spec_text, double speed) {
    if (!(speed >= 0.0)) throw SpecError("device '" + spec_text + "': the replay speed must be >= 0");
    return speed;
}

class ReplayDevice final : public Device {
public:
    ReplayDevice(const DeviceSpec& spec, const OpenOptions& options)
        : Device(spec.text), m_path(spec.path), m_speed(checked_speed(spec.text, options.speed)),
          m_parser(spec.path, /*strict=*/true) {
        m_parser.limit_times(max_time(m_speed), max_time_why(m_speed));
        do {
            m_fd = ::open(m_path.c_str(), O_RDONLY | O_CLOEXEC);
        } while (m_fd < 0 && errno == EINTR);
        if (m_fd < 0) throw Error(Location{m_path, {}, {}, {}}, std::string("cannot open: ") + std::strerror(errno));
        // A capture declares its format on its first line; anything else is read as a take.
        std::string head;
        while (head.find('\n') == std::string::npos && !m_eof)
            read_chunk(head);
        const std::string first_line = head.substr(0, head.find('\n'));
        if (detect_format(first_line) == Format::stream) {
            m_parser.push(head, Clock::time_point{}, m_queue); // may throw: a bad file fails to open
            if (m_eof) {
                m_parser.finish(Clock::time_point{}, m_queue);
                close_file();
            }
            sync_tracks();
            if (!m_parser.device().empty()) m_description = m_parser.device();
            return;
        }
        close_file();
        const Take take = read_any_take(m_path); // throws Error naming the file and the place
        m_description = take.device.empty() ? "replay of " + m_path : take.device;
        m_nominal_rate_hz = take.rate_hz;
        check_times(take, m_path);
        queue(take);
    }
    // A take already in memory (an import): nothing is read, nothing can fail later.
    ReplayDevice(const std::string& spec_text, const Take& take, TakeSource source, const OpenOptions& options)
        : Device(spec_text), m_path(source.description), m_speed(checked_speed(spec_text, options.speed)),
          m_parser(source.description, /*strict=*/true), m_description(std::move(source.description)) {
        m_nominal_rate_hz = source.nominal_rate_hz;
        m_counters = std::move(source.counters);
        check_times(take, m_path);
        queue(take);
    }
    ~ReplayDevice() override { close_file(); }

    std::string describe() const override { return m_description; }

    Clock::time_point next_due() const noexcept override {
        if (m_next < m_queue.size()) return due(m_queue[m_next].sample.t);
        return m_origin; // more to read, an error to report, or the end: due now
    }

protected:
    void on_start(Clock::time_point origin) override { m_origin = origin; }

    bool on_read(std::vector<DeviceSample>& out, Clock::time_point now) override {
        std::size_t delivered = 0;
        for (;;) {
            if (m_next == m_queue.size()) {
                if (!m_error.empty()) throw Error(m_error);
                if (m_eof) return false;
                refill();
                continue;
            }
            if (m_speed == 0.0 ? delivered == kFastBatch : due(m_queue[m_next].sample.t) > now) return true;
            DeviceSample s = m_queue[m_next++];
            s.arrival = now;
            out.push_back(s);
            ++delivered;
        }
    }

    void on_stop() override { close_file(); }

private:
    // A take's samples are checked against the bound before anything plays (capture records are
    // checked by the parser as they are read).
    void check_times(const Take& take, const std::string& source) const {
        const double bound = max_time(m_speed);
        for (const Track& track : take.tracks) {
            if (track.samples.empty() || !(track.samples.back().t > bound)) continue;
            std::size_t i = 0;
            while (!(track.samples[i].t > bound)) ++i;
            throw Error(Location{source, {}, {}, "track '" + track.id + "', sample " + std::to_string(i)},
                        "t = " + json::number(track.samples[i].t) + " s " + max_time_why(m_speed));
        }
    }

    // Queues every sample of `take` in capture order: merged by time, ties to the earlier track.
    void queue(const Take& take) {
        for (const Track& track : take.tracks)
            m_tracks.push_back({track.id, track.character, track.extra_json});
        for (const SampleRef& r : time_order(take)) {
            DeviceSample s;
            s.track = static_cast<std::uint32_t>(r.track);
            s.sample = take.tracks[r.track].samples[r.sample];
            m_queue.push_back(s);
        }
        m_eof = true;
    }

    Clock::time_point due(double t) const noexcept {
        if (m_speed == 0.0) return m_origin;
        const auto offset = std::chrono::duration<double>(std::max(t, 0.0) / m_speed);
        return m_origin + std::chrono::duration_cast<Clock::duration>(offset);
    }

    void read_chunk(std::string& into) {
        char buffer[kChunk];
        for (;;) {
            const ssize_t got = ::read(m_fd, buffer, sizeof buffer);
            if (got < 0 && errno == EINTR) continue;
            if (got < 0) throw Error(Location{m_path, {}, {}, {}}, std::string("cannot read: ") + std::strerror(errno));
            if (got == 0) m_eof = true;
            into.append(buffer, static_cast<std::size_t>(got));
            return;
        }
    }

    // Parses the next chunk of a capture; a bad line is remembered and reported once the samples
    // before it have been delivered.
    void refill() {
        m_queue.clear();
        m_next = 0;
        try {
            std::string chunk;
            read_chunk(chunk);
            m_parser.push(chunk, Clock::time_point{}, m_queue);
            if (m_eof) m_parser.finish(Clock::time_point{}, m_queue);
        } catch (const Error& e) {
            m_error = e.what();
            m_eof = true;
        }
        sync_tracks();
        if (m_eof) close_file();
    }

    void sync_tracks() {
        m_tracks = m_parser.tracks();
        m_nominal_rate_hz = m_parser.rate_hz();
        m_counters.malformed_lines = m_parser.malformed();
    }

    void close_file() noexcept {
        if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
    }

    std::string m_path;
    double m_speed;
    StreamParser m_parser;
    int m_fd = -1;
    bool m_eof = false;
    std::string m_description = "replay of " + m_path;
    std::vector<DeviceSample> m_queue;
    std::size_t m_next = 0;
    std::string m_error;
    Clock::time_point m_origin{};
};

} // namespace

std::unique_ptr<Device> open_replay(const DeviceSpec& spec, const OpenOptions& options) {
    return std::make_unique<ReplayDevice>(spec, options);
}

std::unique_ptr<Device> play_take(const std::string& spec_text, const Take& take, TakeSource source,
                                  const OpenOptions& options) {
    return std::make_unique<ReplayDevice>(spec_text, take, std::move(source), options);
}

} // namespace smd::devices::detail
