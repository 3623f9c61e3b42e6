#pragma once
// The crash-safe recorder: samples from a DeviceSet in, a take out, every sample journalled
// (journal.hpp) as it arrives. A streaming state machine (DESIGN §6.3): push() batches, finish()
// builds the take, reset(). record() is the loop smd-record runs: wait, push, status, until the
// sources end, a device fails, the duration passes or a stop is requested.
//
// Time base (TimeBase::device, the default, or TimeBase::host; out_of_order counts the samples
// dropped), measured rates, "start_unix_s" (to the millisecond) and dropouts: docs/devices.md#time.
// The take's rate_hz is the mean of the measured rates of its tracks of at least two samples; without
// one, the devices' nominal rate, else 90 Hz.

#include <smd/devices/device_set.hpp>
#include <smd/devices/journal.hpp>
#include <smd/take.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smd::devices {

enum class TimeBase { device, host };

struct RecorderOptions {
    TimeBase time_base = TimeBase::device;
    std::string journal_path; // "" records without a journal
    Clock::duration sync_interval = std::chrono::milliseconds(100);
    // Per device index: the name of its track (smd-record --track ID=SPEC). The device's first track
    // is named ID, any further one ID.<its own id>. Devices not listed keep their tracks' ids.
    std::map<std::size_t, std::string> track_names;
};

struct TrackStats {
    std::string id;
    std::uint64_t samples = 0;
    std::uint64_t out_of_order = 0; // dropped: time did not increase
    std::uint64_t dropouts = 0;
    double measured_rate_hz = 0.0; // over the whole track so far
    double recent_rate_hz = 0.0;   // samples per second of arrival over the last full second
};

struct JournalLatency {
    std::uint64_t batches = 0;
    Clock::duration max{};   // arrival of a batch's earliest sample → its write to the journal returned
    Clock::duration total{}; // sum over batches (mean = total / batches)
};

// (n − 1) / (t_last − t_first), 0 for fewer than two samples.
double measured_rate(const Track& track) noexcept;
// Sets each track's "measured_rate_hz" member and the take's rate_hz (the rule above), with
// `fallback_hz` when no track has two samples.
void apply_measured_rates(Take& take, double fallback_hz);

class Recorder {
public:
    explicit Recorder(RecorderOptions options);

    // Journals and keeps `batch` (samples of `devices`). Throws Error when the journal cannot be written.
    void push(const DeviceSet& devices, const std::vector<DeviceSample>& batch);
    // fdatasyncs the journal now (record() does at the end; while recording, the journal's own
    // thread does it every half sync_interval).
    void sync();
    // The take so far: tracks with samples, measured rates, device names. Throws Error when no sample
    // was recorded. The journal stays until remove_journal().
    Take finish(const DeviceSet& devices);
    void remove_journal();
    // Starts over: forgets samples, tracks and counts; the journal is deleted and created afresh.
    void reset();

    const std::vector<TrackStats>& stats() const noexcept { return m_stats; }
    std::uint64_t samples() const noexcept { return m_samples; }
    const JournalLatency& latency() const noexcept { return m_latency; }
    const Journal* journal() const noexcept { return m_journal.get(); }

private:
    struct Route {
        std::size_t track;           // index into m_take.tracks
        double nominal_period = 0.0; // seconds, 0 when unknown
        Clock::time_point window_start{};
        std::uint64_t window_count = 0;
    };
    Route& route(const DeviceSet& devices, std::uint32_t device, std::uint32_t track);
    std::string unique_id(std::string id) const;

    RecorderOptions m_options;
    Take m_take;
    std::vector<TrackStats> m_stats;
    std::map<std::pair<std::uint32_t, std::uint32_t>, Route> m_routes;
    std::unique_ptr<Journal> m_journal;
    bool m_header_written = false;
    std::string m_buffer;
    std::uint64_t m_samples = 0;
    Clock::time_point m_origin{};
    JournalLatency m_latency;
};

struct RecordOptions {
    std::optional<std::chrono::duration<double>> duration; // stop after this much host time
    // Readable → stop (a signal handler's self-pipe), and a flag checked on every wake-up.
    int wake_fd = -1;
    const std::atomic<bool>* stop_requested = nullptr;
    // Called about every status_interval with the recorder's stats (smd-record's live status line).
    std::function<void(const Recorder&, const DeviceSet&)> on_status;
    Clock::duration status_interval = std::chrono::milliseconds(500);
};

enum class RecordEnd { sources_ended, duration, stopped, device_failed };

struct RecordOutcome {
    RecordEnd end = RecordEnd::sources_ended;
    std::vector<std::string> device_errors; // the failed devices' messages
    double elapsed_s = 0.0;                 // host time from start to end
};

// Starts `devices`, feeds `recorder` until the recording ends, stops the devices. Throws Error when
// the journal cannot be written (what was captured stays in it).
RecordOutcome record(DeviceSet& devices, Recorder& recorder, const RecordOptions& options);

// "left 998/s, right 1001/s | dropouts 0 | malformed 2" for a live status line.
std::string status_line(const Recorder& recorder, const DeviceSet& devices);

} // namespace smd::devices
