// The OSC driver (osc:[HOST:]PORT): trackers sent as Open Sound Control messages over UDP in the
// address layout of VRChat's OSC trackers, which VR applications and tracking bridges send:
//   /tracking/trackers/N/position   3 floats x y z, metres
//   /tracking/trackers/N/rotation   3 floats, Euler angles in degrees
//   /tracking/trackers/head/position, /tracking/trackers/head/rotation
// in Unity's world: left-handed, +Y up, +Z forward, and Unity's Euler order (z first, then x, then
// y: q = qy ⊗ qx ⊗ qz). One track per tracker, "tracker-N" or "head", made on its first message.
//
// Frame. Ours is right-handed, +Y up: mirroring Unity's z axis maps one onto the other. A position
// (x, y, z) becomes (x, y, −z); a rotation R becomes M R M (M = diag(1, 1, −1)), which for Unity's
// Euler angles (ex, ey, ez) is q = qy(−ey) ⊗ qx(−ex) ⊗ qz(ez), each q·(θ) the right-handed rotation
// by θ about that axis (equivalently Unity's quaternion (w, x, y, z) becomes (w, −x, −y, z)).
//
// Pairing. A sample is made when a tracker's pair is complete: a position and a rotation, both
// received since its last sample, in either order, in one bundle or in separate datagrams. A second
// position before any rotation (a sender of positions only, or a lost datagram) first makes a sample
// of the waiting one with the tracker's latest rotation (identity before any); a second rotation
// before any position replaces the waiting one. A half still waiting when the device stops is lost.
//
// Time. OSC messages carry no time stamp, and bundle time tags are the sender's wish of when to act
// (usually "immediately"), so a sample's t is the host's arrival time of the datagram that completed
// it, in seconds since the recording's origin (steady_clock, read for each datagram); two samples of
// a tracker completed by one datagram are 1 µs apart.
//
// The socket is ours, bound like udp:'s (127.0.0.1 unless told otherwise: liblo's servers cannot bind
// one address), and liblo decodes the messages (lo_message_deserialise); bundles, nested too, are
// unpacked here. A datagram or message that is not such a tracker message (not OSC, a malformed
// bundle, an unknown address, type tags other than three floats or doubles, a non-finite value) is
// counted as malformed and skipped with a located warning (the first 20), never fatal.
//
// Bounds. Before liblo sees a message, its whole layout is checked here against the bytes received
// (OSC 1.0): a size that is a multiple of 4, the address and the type tags NUL-terminated and
// zero-padded inside the message, and every argument's size — fixed, a padded string, or a blob's
// declared size — inside what is left, the arguments ending exactly at the message's end. liblo
// 0.31 reads a blob's size before checking that its 4 bytes are there; a sender must not be able to
// make us read past a datagram. Bundle elements are checked the same way (size, alignment, nesting).
// A stream can create at most 64 trackers (StreamParser::kMaxTracks, the bound of every live
// source): a message for a 65th is counted and skipped.
#include "drivers.hpp"
#include "udp_socket.hpp"

#include <smd/devices/stream_parser.hpp>

#include <lo/lo.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <sys/socket.h>
#include <unistd.h>

namespace smd::devices::detail {

namespace {

constexpr std::size_t kBuffer = 1 << 16;     // the largest UDP payload
constexpr int kDatagramsPerRead = 256;       // bounded, so that other devices are served too
constexpr int kMaxBundleDepth = 8;           // nested bundles deeper than this are malformed
constexpr std::size_t kMaxTrackerDigits = 4; // /tracking/trackers/N: N up to 9999
constexpr std::string_view kPrefix = "/tracking/trackers/";
constexpr double kDegree = 3.14159265358979323846 / 180.0;
constexpr double kNudge = 1e-6; // seconds between two samples of a tracker completed by one datagram

struct MessageFree {
    void operator()(lo_message m) const noexcept { lo_message_free(m); }
};
using Message = std::unique_ptr<std::remove_pointer_t<lo_message>, MessageFree>;

std::uint32_t big_endian_32(const unsigned char* p) noexcept {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

// The size of the OSC string (NUL-terminated, zero-padded to 4 bytes) at data[0..size), or nullopt
// when it does not end inside it.
std::optional<std::size_t> padded_string(const unsigned char* data, std::size_t size) noexcept {
    const void* nul = std::memchr(data, 0, size);
    if (nul == nullptr) return std::nullopt;
    const auto length = static_cast<std::size_t>(static_cast<const unsigned char*>(nul) - data);
    const std::size_t padded = (length / 4 + 1) * 4;
    if (padded > size) return std::nullopt;
    for (std::size_t i = length; i < padded; ++i)
        if (data[i] != 0) return std::nullopt;
    return padded;
}

// What is wrong with the layout of the OSC message data[0..size) (the header's bounds), or nothing.
std::optional<std::string> layout_error(const unsigned char* data, std::size_t size) {
    const auto not_osc = [size] { return "not an OSC message or bundle (" + std::to_string(size) + " bytes)"; };
    if (size == 0 || size % 4 != 0 || data[0] != '/') return not_osc();
    const std::optional<std::size_t> address = padded_string(data, size);
    if (!address) return not_osc();
    const std::string path(reinterpret_cast<const char*>(data));
    const std::string quoted = "'" + path.substr(0, 60) + "'";
    std::size_t at = *address;
    if (at == size || data[at] != ',') return quoted + ": no type tags";
    const std::optional<std::size_t> tags_size = padded_string(data + at, size - at);
    if (!tags_size) return quoted + ": type tags not terminated inside the message";
    const std::string_view tags(reinterpret_cast<const char*>(data + at + 1));
    at += *tags_size;
    for (const char tag : tags) {
        const std::size_t left = size - at;
        std::size_t need = 0;
        switch (tag) {
        case 'i': case 'f': case 'c': case 'r': case 'm': need = 4; break;
        case 'h': case 't': case 'd': need = 8; break;
        case 'T': case 'F': case 'N': case 'I': case '[': case ']': need = 0; break;
        case 's': case 'S': {
            const std::optional<std::size_t> string = padded_string(data + at, left);
            if (!string) return quoted + ": a string argument runs past the message's end";
            need = *string;
            break;
        }
        case 'b': {
            if (left < 4) return quoted + ": a blob's size is cut";
            const std::uint32_t declared = big_endian_32(data + at);
            if (declared > left - 4)
                return quoted + ": a blob of " + std::to_string(declared) + " bytes in " + std::to_string(left - 4) +
                       " left";
            need = 4 + (std::size_t{declared} + 3) / 4 * 4;
            break;
        }
        default: return quoted + ": unknown type tag '" + std::string(1, tag) + "'";
        }
        if (need > left)
            return quoted + ": arguments cut (type tags ," + std::string(tags.substr(0, 16)) + ", " +
                   std::to_string(size) + " bytes)";
        at += need;
    }
    if (at != size) return quoted + ": " + std::to_string(size - at) + " bytes after the arguments";
    return std::nullopt;
}

// Unity's Euler angles (degrees) → our right-handed quaternion (the header's formula).
glm::dquat from_unity_euler(double ex, double ey, double ez) {
    return glm::angleAxis(-ey * kDegree, glm::dvec3(0.0, 1.0, 0.0)) *
           glm::angleAxis(-ex * kDegree, glm::dvec3(1.0, 0.0, 0.0)) *
           glm::angleAxis(ez * kDegree, glm::dvec3(0.0, 0.0, 1.0));
}

class OscDevice final : public Device {
public:
    explicit OscDevice(const DeviceSpec& spec)
        : Device(spec.text), m_name("osc " + spec.host + ":" + std::to_string(spec.port)) {
        const UdpSocket socket = bind_udp(spec.host, spec.port, m_name);
        m_fd = socket.fd;
        m_port = socket.port;
        m_name = "osc " + spec.host + ":" + std::to_string(m_port);
    }
    ~OscDevice() override {
        if (m_fd >= 0) ::close(m_fd);
    }

    std::string describe() const override { return m_name; }
    int wait_fd() const noexcept override { return m_fd; }
    std::uint16_t port() const noexcept override { return m_port; }

protected:
    void on_start(Clock::time_point origin) override { m_origin = origin; }

    bool on_read(std::vector<DeviceSample>& out, Clock::time_point) override {
        for (int i = 0; i < kDatagramsPerRead; ++i) {
            ssize_t got = 0;
            do {
                got = ::recv(m_fd, m_buffer.data(), m_buffer.size(), MSG_DONTWAIT);
            } while (got < 0 && errno == EINTR);
            if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
            if (got < 0) fail("cannot receive", errno);
            ++m_datagrams;
            m_arrival = Clock::now();
            packet(m_buffer.data(), static_cast<std::size_t>(got), 0, out);
        }
        return true;
    }

    void on_stop() override {
        if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
    }

private:
    // What a tracker has received since its last sample, and what it last had.
    struct Tracker {
        std::string name; // "1", "head"
        std::uint32_t track = 0;
        bool position_waiting = false;
        bool rotation_waiting = false;
        glm::dvec3 p{0.0};
        glm::dquat q{1.0, 0.0, 0.0, 0.0}; // the latest rotation (identity before any)
        glm::dquat waiting_q{1.0, 0.0, 0.0, 0.0};
        Clock::time_point position_arrival{};
        Clock::time_point rotation_arrival{};
        double last_t = -1.0;
    };

    [[noreturn]] void fail(const std::string& what, int error) const {
        throw Error(Location{m_name, {}, {}, {}}, what + ": " + std::strerror(error));
    }

    void reject(const std::string& message) {
        ++m_counters.malformed_lines;
        if (m_counters.warnings.size() < DeviceCounters::kMaxWarnings)
            m_counters.warnings.push_back(
                format_location(Location{m_name, {}, {}, "datagram " + std::to_string(m_datagrams)}) + ": " + message +
                " (skipped)");
    }

    // A datagram or a bundle element: a message or a bundle.
    void packet(unsigned char* data, std::size_t size, int depth, std::vector<DeviceSample>& out) {
        if (size >= 8 && std::memcmp(data, "#bundle", 8) == 0) return bundle(data, size, depth, out);
        message(data, size, out);
    }

    // "#bundle\0", an 8-byte time tag (ignored: see the header), then elements: a 32-bit big-endian
    // size (a multiple of 4) and that many bytes.
    void bundle(unsigned char* data, std::size_t size, int depth, std::vector<DeviceSample>& out) {
        if (depth >= kMaxBundleDepth) return reject("bundles nested deeper than " + std::to_string(kMaxBundleDepth));
        if (size < 16 || size % 4 != 0) return reject("malformed bundle (" + std::to_string(size) + " bytes)");
        std::size_t at = 16;
        while (at < size) {
            if (size - at < 4) return reject("malformed bundle: an element's size is cut");
            const std::uint32_t element = big_endian_32(data + at);
            at += 4;
            if (element == 0 || element % 4 != 0 || element > size - at)
                return reject("malformed bundle: element of " + std::to_string(element) + " bytes in " +
                              std::to_string(size - at) + " left");
            packet(data + at, element, depth + 1, out);
            at += element;
        }
    }

    void message(unsigned char* data, std::size_t size, std::vector<DeviceSample>& out) {
        if (const std::optional<std::string> error = layout_error(data, size)) return reject(*error);
        const auto not_osc = [size] { return "not an OSC message or bundle (" + std::to_string(size) + " bytes)"; };
        const char* path = lo_get_path(data, static_cast<ssize_t>(size));
        if (path == nullptr) return reject(not_osc());
        const std::string address(path);
        int result = 0;
        const Message m(lo_message_deserialise(data, size, &result));
        if (!m) return reject(not_osc());
        const std::string_view view(address);
        // /tracking/trackers/NAME/KIND
        const std::size_t slash =
            view.size() > kPrefix.size() ? view.find('/', kPrefix.size()) : std::string_view::npos;
        const std::string_view name =
            slash == std::string_view::npos ? std::string_view() : view.substr(kPrefix.size(), slash - kPrefix.size());
        const std::string_view kind = slash == std::string_view::npos ? std::string_view() : view.substr(slash + 1);
        const bool number = !name.empty() && name.size() <= kMaxTrackerDigits && name.front() >= '1' &&
                            name.front() <= '9' && name.find_first_not_of("0123456789") == std::string_view::npos;
        if (view.substr(0, kPrefix.size()) != kPrefix || !(number || name == "head") ||
            !(kind == "position" || kind == "rotation"))
            return reject("unknown address '" + address +
                          "' (expected /tracking/trackers/N/position or /rotation, N a number or head)");
        const char* types = lo_message_get_types(m.get());
        const std::string tags = types != nullptr ? types : "";
        if (tags.size() != 3 || tags.find_first_not_of("fd") != std::string::npos)
            return reject("'" + address + "': type tags ," + tags + " (expected ,fff: three floats)");
        lo_arg** argv = lo_message_get_argv(m.get());
        double v[3];
        for (std::size_t i = 0; i < 3; ++i) {
            // liblo's arguments point into the message, 4-byte aligned: copied out, not read through
            // lo_arg (a union of 8-byte alignment).
            if (tags[i] == 'f') {
                float f = 0.0f;
                std::memcpy(&f, argv[i], sizeof f);
                v[i] = static_cast<double>(f);
            } else {
                std::memcpy(&v[i], argv[i], sizeof v[i]);
            }
            if (!std::isfinite(v[i])) return reject("'" + address + "': a value is not a finite number");
        }
        Tracker* found = tracker_of(name);
        if (found == nullptr)
            return reject("'" + address + "': a tracker beyond the " + std::to_string(StreamParser::kMaxTracks) +
                          " a stream may create");
        Tracker& tracker = *found;
        if (kind == "position") {
            if (tracker.position_waiting) emit(tracker, tracker.q, tracker.position_arrival, out);
            tracker.p = glm::dvec3(v[0], v[1], -v[2]);
            tracker.position_waiting = true;
            tracker.position_arrival = m_arrival;
        } else {
            tracker.waiting_q = from_unity_euler(v[0], v[1], v[2]);
            tracker.rotation_waiting = true;
            tracker.rotation_arrival = m_arrival;
        }
        if (tracker.position_waiting && tracker.rotation_waiting) {
            tracker.q = tracker.waiting_q;
            emit(tracker, tracker.q, std::max(tracker.position_arrival, tracker.rotation_arrival), out);
        }
    }

    // A sample of the waiting position with rotation q, arrived at `arrival`.
    void emit(Tracker& tracker, const glm::dquat& q, Clock::time_point arrival, std::vector<DeviceSample>& out) {
        double t = std::chrono::duration<double>(arrival - m_origin).count();
        if (t <= tracker.last_t) t = tracker.last_t + kNudge;
        tracker.last_t = t;
        DeviceSample s;
        s.track = tracker.track;
        s.sample.t = t;
        s.sample.p = tracker.p;
        s.sample.q = q;
        s.arrival = arrival;
        out.push_back(s);
        tracker.position_waiting = false;
        tracker.rotation_waiting = false;
    }

    // nullptr when the tracker is new and kMaxTracks exist.
    Tracker* tracker_of(std::string_view name) {
        for (Tracker& tracker : m_trackers)
            if (tracker.name == name) return &tracker;
        if (m_trackers.size() >= StreamParser::kMaxTracks) return nullptr;
        Tracker tracker;
        tracker.name = std::string(name);
        tracker.track = static_cast<std::uint32_t>(m_tracks.size());
        m_tracks.push_back(TrackInfo{name == "head" ? "head" : "tracker-" + std::string(name), {}, {}});
        m_trackers.push_back(std::move(tracker));
        return &m_trackers.back();
    }

    std::string m_name;
    int m_fd = -1;
    std::uint16_t m_port = 0;
    Clock::time_point m_origin{};
    Clock::time_point m_arrival{}; // of the datagram being decoded
    std::uint64_t m_datagrams = 0;
    std::vector<unsigned char> m_buffer = std::vector<unsigned char>(kBuffer);
    std::vector<Tracker> m_trackers;
};

} // namespace

std::unique_ptr<Device> open_osc(const DeviceSpec& spec) { return std::make_unique<OscDevice>(spec); }

} // namespace smd::devices::detail
