// The OSC tracker decoder (osc_decoder.hpp: addresses, frame, pairing, time and bounds).
#include <smd/devices/osc_decoder.hpp>

#include <smd/devices/stream_parser.hpp>

#include <lo/lo.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

namespace smd::devices {

namespace {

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

} // namespace

OscDecoder::OscDecoder(std::string source, Clock::time_point origin) : m_source(std::move(source)), m_origin(origin) {}

void OscDecoder::datagram(const unsigned char* data, std::size_t size, Clock::time_point arrival,
                          std::vector<DeviceSample>& out) {
    ++m_datagrams;
    m_arrival = arrival;
    if (size > kMaxDatagramBytes)
        return reject("a datagram of " + std::to_string(size) + " bytes (at most " +
                      std::to_string(kMaxDatagramBytes) + ")");
    m_buffer.assign(data, data + size);
    packet(m_buffer.data(), size, 0, out);
}

void OscDecoder::reject(const std::string& message) {
    ++m_malformed;
    if (m_warnings.size() < DeviceCounters::kMaxWarnings)
        m_warnings.push_back(format_location(Location{m_source, {}, {}, "datagram " + std::to_string(m_datagrams)}) +
                             ": " + message + " (skipped)");
}

// A datagram or a bundle element: a message or a bundle.
void OscDecoder::packet(unsigned char* data, std::size_t size, int depth, std::vector<DeviceSample>& out) {
    if (size >= 8 && std::memcmp(data, "#bundle", 8) == 0) return bundle(data, size, depth, out);
    message(data, size, out);
}

// "#bundle\0", an 8-byte time tag (ignored: see the header), then elements: a 32-bit big-endian
// size (a multiple of 4) and that many bytes.
void OscDecoder::bundle(unsigned char* data, std::size_t size, int depth, std::vector<DeviceSample>& out) {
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

void OscDecoder::message(unsigned char* data, std::size_t size, std::vector<DeviceSample>& out) {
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
    const std::size_t slash = view.size() > kPrefix.size() ? view.find('/', kPrefix.size()) : std::string_view::npos;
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
void OscDecoder::emit(Tracker& tracker, const glm::dquat& q, Clock::time_point arrival, std::vector<DeviceSample>& out) {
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

OscDecoder::Tracker* OscDecoder::tracker_of(std::string_view name) {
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

} // namespace smd::devices
