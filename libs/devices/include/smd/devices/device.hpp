#pragma once
// The device interface (DESIGN §2, libs/devices): a source of timestamped 6-DoF samples, one or more
// tracks, opened from a spec string, driven without threads. A device either has a file descriptor
// to wait on (stdin, a UDP socket) or a time at which its next sample is due (a replay); DeviceSet
// (device_set.hpp) waits on several at once. Every sample carries two times: the device's own time
// stamp (Sample::t, seconds) and its arrival on the host's monotonic clock (std::chrono::steady_clock),
// the one clock all devices of a recording share.
//
// Specs: docs/devices.md#device-specs (OpenOptions::speed paces replay: and survive-rec:).
// A new kind is a parse rule in parse_spec and a Device subclass.

#include <smd/error.hpp>
#include <smd/sample.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace smd::devices {

using Clock = std::chrono::steady_clock;

// A bad device spec: a usage error (tools exit 2), unlike a device that fails to open (exit 1).
class SpecError : public Error {
public:
    using Error::Error;
};

enum class DeviceKind { replay, stdin_stream, udp, osc, spacemouse, survive_rec };

// A spec split into its parts. parse_spec throws SpecError saying what is wrong and what is expected.
struct DeviceSpec {
    DeviceKind kind = DeviceKind::replay;
    std::string text;       // the spec as given
    std::string path;       // replay, survive_rec
    std::string host;       // udp, osc: address to bind (default 127.0.0.1)
    std::uint16_t port = 0; // udp, osc: 0 binds an ephemeral port (Device::describe names it)
    std::size_t index = 0;  // spacemouse: which of the connected ones, 0 = the first
};
DeviceSpec parse_spec(const std::string& spec);

// A device whose track gets a name, "ID=SPEC" (smd-record --track): throws SpecError when the text
// has no '=' or an empty ID, or when SPEC is not a device spec.
struct TrackSpec {
    std::string id;
    DeviceSpec device;
};
TrackSpec parse_track_spec(const std::string& text);

// What enumerate() lists: the kinds of device this build can open, with the form of their spec.
struct DeviceEntry {
    std::string spec;        // "replay:FILE", "stdin", "udp:HOST:PORT"
    std::string description; // one line
};
std::vector<DeviceEntry> enumerate();

struct OpenOptions {
    // Replay speed: 1 plays at the recorded pace, K plays K times faster, 0 as fast as possible.
    double speed = 1.0;
};

struct TrackInfo {
    std::string id;
    std::string character;  // "" when the source names none
    std::string extra_json; // other members of the track's header entry ("" = none)
};

struct DeviceSample {
    std::uint32_t device = 0; // index in the DeviceSet (0 for a device used alone)
    std::uint32_t track = 0;  // index into Device::tracks()
    Sample sample;            // t: the device's own time stamp, seconds
    Clock::time_point arrival;
};

enum class DeviceState { opened, running, ended, failed };

// What a device counts while running. Malformed lines are skipped, never fatal.
struct DeviceCounters {
    std::uint64_t samples = 0;
    std::uint64_t malformed_lines = 0;
    std::vector<std::string> warnings; // the first kMaxWarnings located messages
    static constexpr std::size_t kMaxWarnings = 20;
};

class Device {
public:
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;
    virtual ~Device();

    const std::string& spec() const noexcept { return m_spec; }
    // What the take's "device" member says, e.g. the replayed take's device or "udp 127.0.0.1:9000".
    virtual std::string describe() const = 0;
    // The rate the source declares (a take's rate_hz, a stream header's), 0 when unknown.
    double nominal_rate_hz() const noexcept { return m_nominal_rate_hz; }
    // Tracks known so far: a stream may name new ones as it goes; indices never change.
    const std::vector<TrackInfo>& tracks() const noexcept { return m_tracks; }
    const DeviceCounters& counters() const noexcept { return m_counters; }
    DeviceState state() const noexcept { return m_state; }
    // Why the device failed (state() == failed), naming the device and the place.
    const std::string& error() const noexcept { return m_error; }

    // `origin` is time zero of the recording: a replay plays the sample stamped t at origin + t/speed.
    void start(Clock::time_point origin);
    // The descriptor to wait on for input (-1: none), and when the next sample is due without one
    // (Clock::time_point::max(): never). Meaningful while running.
    virtual int wait_fd() const noexcept { return -1; }
    virtual Clock::time_point next_due() const noexcept { return Clock::time_point::max(); }
    // The local port a network device is bound to (after an ephemeral bind), 0 for other devices.
    virtual std::uint16_t port() const noexcept { return 0; }
    // Appends what has arrived (never blocks, never throws: a failure moves the state to failed) and
    // returns how many samples were appended.
    std::size_t read(std::vector<DeviceSample>& out);
    void stop();

protected:
    explicit Device(std::string spec) : m_spec(std::move(spec)) {}
    virtual void on_start(Clock::time_point origin) = 0;
    // Appends samples; returns false at the source's end. Throws Error on failure.
    virtual bool on_read(std::vector<DeviceSample>& out, Clock::time_point now) = 0;
    virtual void on_stop() {}

    std::vector<TrackInfo> m_tracks;
    DeviceCounters m_counters;
    double m_nominal_rate_hz = 0.0;

private:
    std::string m_spec;
    DeviceState m_state = DeviceState::opened;
    std::string m_error;
};

// Opens the device a spec names: throws SpecError for a malformed spec, Error when the device cannot
// be opened (missing or invalid replay file, an address that cannot be bound).
std::unique_ptr<Device> open_device(const std::string& spec, const OpenOptions& options = {});

// The port a udp or osc device is bound to (after an ephemeral bind), 0 for other devices.
inline std::uint16_t bound_port(const Device& device) noexcept { return device.port(); }

} // namespace smd::devices
