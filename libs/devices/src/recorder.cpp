// The crash-safe recorder (recorder.hpp): routes device tracks to take tracks, applies the time
// base, counts dropouts and out-of-order samples, journals every batch the moment it arrives, and
// builds the take with its measured rates. record() is smd-record's loop.
#include <smd/devices/recorder.hpp>

#include <smd/io.hpp>
#include <smd/validate.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace smd::devices {

namespace {

constexpr double kDropoutPeriods = 2.5;
constexpr std::uint64_t kRateWarmup = 10; // samples before a measured rate judges dropouts
constexpr double kHostNudge = 1e-6;       // s: keeps host times of one datagram increasing
constexpr double kDefaultRateHz = 90.0;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string devices_description(const DeviceSet& devices) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < devices.size(); ++i) {
        std::string name = devices[i].describe();
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(std::move(name));
    }
    std::string out;
    for (const std::string& name : names)
        out += (out.empty() ? "" : " + ") + name;
    return out;
}

double nominal_rate(const DeviceSet& devices) {
    for (std::size_t i = 0; i < devices.size(); ++i)
        if (devices[i].nominal_rate_hz() > 0.0) return devices[i].nominal_rate_hz();
    return kDefaultRateHz;
}

} // namespace

double measured_rate(const Track& track) noexcept {
    if (track.samples.size() < 2) return 0.0;
    const double span = track.samples.back().t - track.samples.front().t;
    return span > 0.0 ? static_cast<double>(track.samples.size() - 1) / span : 0.0;
}

void apply_measured_rates(Take& take, double fallback_hz) {
    double sum = 0.0;
    std::size_t rated = 0;
    for (Track& track : take.tracks) {
        const double rate = measured_rate(track);
        // Through the reading layer: extras nest no deeper than its limit, which bounds the
        // recursion of the writer below (and the Error names the track instead of crashing).
        json::Json extras = json::parse_extras(track.extra_json, "track '" + track.id + "' extra_json");
        if (rate > 0.0) {
            extras["measured_rate_hz"] = std::round(rate * 1000.0) / 1000.0;
            sum += rate;
            ++rated;
        }
        track.extra_json = extras.empty() ? std::string() : json::compact(extras);
    }
    take.rate_hz = rated > 0 ? std::round(sum / static_cast<double>(rated) * 1000.0) / 1000.0 : fallback_hz;
}

Recorder::Recorder(RecorderOptions options) : m_options(std::move(options)) {
    if (!m_options.journal_path.empty())
        m_journal = std::make_unique<Journal>(m_options.journal_path, m_options.sync_interval);
}

void Recorder::reset() {
    if (m_journal) { // a new recording, a new journal: one capture never holds two
        m_journal->remove();
        m_journal = std::make_unique<Journal>(m_options.journal_path, m_options.sync_interval);
    }
    m_take = Take{};
    m_stats.clear();
    m_routes.clear();
    m_header_written = false;
    m_buffer.clear();
    m_samples = 0;
    m_latency = {};
}

std::string Recorder::unique_id(std::string id) const {
    const auto taken = [this](const std::string& candidate) { return m_take.find(candidate) != nullptr; };
    if (!taken(id)) return id;
    for (int k = 2;; ++k)
        if (std::string candidate = id + "-" + std::to_string(k); !taken(candidate)) return candidate;
}

Recorder::Route& Recorder::route(const DeviceSet& devices, std::uint32_t device, std::uint32_t track) {
    const auto key = std::make_pair(device, track);
    if (const auto it = m_routes.find(key); it != m_routes.end()) return it->second;
    const Device& source = devices[device];
    const TrackInfo info =
        track < source.tracks().size() ? source.tracks()[track] : TrackInfo{"track-" + std::to_string(track), {}, {}};
    std::string id = info.id;
    if (const auto name = m_options.track_names.find(device); name != m_options.track_names.end()) {
        const bool first = std::none_of(m_routes.begin(), m_routes.end(),
                                        [device](const auto& entry) { return entry.first.first == device; });
        id = first ? name->second : name->second + "." + info.id;
    }
    Track created;
    created.id = unique_id(std::move(id));
    created.character = info.character;
    created.extra_json = info.extra_json;
    Route r;
    r.track = m_take.tracks.size();
    if (source.nominal_rate_hz() > 0.0) r.nominal_period = 1.0 / source.nominal_rate_hz();
    TrackStats stats;
    stats.id = created.id;
    m_take.tracks.push_back(std::move(created));
    m_stats.push_back(std::move(stats));
    return m_routes.emplace(key, r).first->second;
}

void Recorder::push(const DeviceSet& devices, const std::vector<DeviceSample>& batch) {
    if (batch.empty()) return;
    if (m_samples == 0 && m_take.tracks.empty()) {
        m_origin = devices.origin();
        // The wall-clock time of the origin, so that a journal says when its recording started.
        const auto since = std::chrono::system_clock::now().time_since_epoch() - (Clock::now() - m_origin);
        char text[64];
        std::snprintf(text, sizeof text, "{\"start_unix_s\":%.3f}", std::chrono::duration<double>(since).count());
        m_take.extra_json = text;
    }
    m_buffer.clear();
    Clock::time_point earliest = Clock::time_point::max();
    for (const DeviceSample& in : batch) {
        Route& r = route(devices, in.device, in.track);
        Track& track = m_take.tracks[r.track];
        TrackStats& stats = m_stats[r.track];
        Sample s = in.sample;
        if (m_options.time_base == TimeBase::host) s.t = seconds(in.arrival - m_origin);
        if (!track.samples.empty()) {
            const double last = track.samples.back().t;
            if (!(s.t > last)) {
                if (m_options.time_base == TimeBase::device) {
                    ++stats.out_of_order;
                    continue;
                }
                s.t = last + kHostNudge;
            }
            const double period = r.nominal_period > 0.0 ? r.nominal_period
                                  : stats.samples >= kRateWarmup && stats.measured_rate_hz > 0.0
                                      ? 1.0 / stats.measured_rate_hz
                                      : 0.0;
            if (period > 0.0 && s.t - last > kDropoutPeriods * period) ++stats.dropouts;
        }
        track.samples.push_back(s);
        ++stats.samples;
        ++m_samples;
        if (track.samples.size() >= 2)
            stats.measured_rate_hz = static_cast<double>(track.samples.size() - 1) / (s.t - track.samples.front().t);
        if (r.window_count == 0 && r.window_start == Clock::time_point{}) r.window_start = in.arrival;
        ++r.window_count;
        if (const Clock::duration span = in.arrival - r.window_start; span >= std::chrono::seconds(1)) {
            stats.recent_rate_hz = static_cast<double>(r.window_count) / seconds(span);
            r.window_start = in.arrival;
            r.window_count = 0;
        }
        earliest = std::min(earliest, in.arrival);
        if (m_journal) m_buffer += format_stream_record(track.id, s);
    }
    if (!m_journal || m_buffer.empty()) return;
    if (!m_header_written) {
        Take header;
        header.rate_hz = nominal_rate(devices); // provisional: recovery measures the rate
        header.device = devices_description(devices);
        header.extra_json = m_take.extra_json;
        for (const Track& track : m_take.tracks)
            header.tracks.push_back(Track{track.id, track.character, {}, track.extra_json});
        m_buffer.insert(0, format_stream_header(header));
        m_header_written = true;
    }
    m_journal->append(m_buffer);
    const Clock::duration latency = Clock::now() - earliest;
    ++m_latency.batches;
    m_latency.total += latency;
    m_latency.max = std::max(m_latency.max, latency);
}

void Recorder::sync() {
    if (m_journal) m_journal->sync();
}

Take Recorder::finish(const DeviceSet& devices) {
    Take take = m_take;
    std::erase_if(take.tracks, [](const Track& track) { return track.samples.empty(); });
    if (take.tracks.empty()) {
        std::uint64_t malformed = 0;
        for (std::size_t i = 0; i < devices.size(); ++i)
            malformed += devices[i].counters().malformed_lines;
        if (malformed == 0) throw Error("no sample was recorded");
        throw Error("no sample was recorded (" + std::to_string(malformed) + " malformed line" +
                    (malformed == 1 ? "" : "s") + " or message" + (malformed == 1 ? "" : "s") + " skipped)");
    }
    take.device = devices_description(devices);
    apply_measured_rates(take, nominal_rate(devices));
    validate_take(take, "<recording>"); // renormalizes quaternions that are unit only to 5%
    return take;
}

void Recorder::remove_journal() {
    if (m_journal) m_journal->remove();
    m_journal.reset();
}

RecordOutcome record(DeviceSet& devices, Recorder& recorder, const RecordOptions& options) {
    RecordOutcome outcome;
    devices.start();
    const Clock::time_point origin = devices.origin();
    const Clock::time_point end = options.duration
                                      ? origin + std::chrono::duration_cast<Clock::duration>(*options.duration)
                                      : Clock::time_point::max();
    Clock::time_point next_status = options.on_status ? origin + options.status_interval : Clock::time_point::max();
    std::vector<DeviceSample> batch;
    batch.reserve(4096);
    try {
        for (;;) {
            batch.clear();
            const Clock::time_point deadline = std::min(end, next_status);
            const bool woken = devices.wait(batch, deadline, options.wake_fd);
            recorder.push(devices, batch);
            const Clock::time_point now = Clock::now();
            if (now >= next_status) {
                options.on_status(recorder, devices);
                next_status = now + options.status_interval;
            }
            if (devices.any_failed()) {
                outcome.end = RecordEnd::device_failed;
                break;
            }
            if (woken || (options.stop_requested != nullptr && options.stop_requested->load())) {
                outcome.end = RecordEnd::stopped;
                break;
            }
            if (now >= end) {
                outcome.end = RecordEnd::duration;
                break;
            }
            if (devices.all_done()) {
                outcome.end = RecordEnd::sources_ended;
                break;
            }
        }
    } catch (...) {
        devices.stop();
        throw;
    }
    devices.stop();
    recorder.sync();
    for (std::size_t i = 0; i < devices.size(); ++i)
        if (devices[i].state() == DeviceState::failed) outcome.device_errors.push_back(devices[i].error());
    outcome.elapsed_s = seconds(Clock::now() - origin);
    return outcome;
}

std::string status_line(const Recorder& recorder, const DeviceSet& devices) {
    std::string out;
    std::uint64_t dropouts = 0;
    std::uint64_t out_of_order = 0;
    for (const TrackStats& stats : recorder.stats()) {
        char rate[32];
        std::snprintf(rate, sizeof rate, " %.0f/s", stats.recent_rate_hz);
        out += (out.empty() ? "" : "  ") + stats.id + rate;
        dropouts += stats.dropouts;
        out_of_order += stats.out_of_order;
    }
    std::uint64_t malformed = 0;
    for (std::size_t i = 0; i < devices.size(); ++i)
        malformed += devices[i].counters().malformed_lines;
    if (out.empty()) out = "waiting for samples";
    out += " | " + std::to_string(recorder.samples()) + " samples | dropouts " + std::to_string(dropouts);
    if (out_of_order > 0) out += " | out of order " + std::to_string(out_of_order);
    out += " | malformed " + std::to_string(malformed);
    return out;
}

} // namespace smd::devices
