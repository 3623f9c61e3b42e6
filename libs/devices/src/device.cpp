// The device interface (device.hpp): spec parsing, the list of kinds, opening, and the state
// machine every driver shares (opened → running → ended | failed), which turns a driver's exception
// into a failed state with its message, so that a recording keeps what it captured before.
#include <smd/devices/device.hpp>

#include "drivers.hpp"

#include <charconv>
#include <exception>

namespace smd::devices {

namespace {

[[noreturn]] void bad_spec(const std::string& spec, const std::string& why) {
    throw SpecError(
        "device '" + spec + "': " + why +
        " (expected replay:FILE, stdin, udp:[HOST:]PORT, osc:[HOST:]PORT, spacemouse[:N] or survive-rec:FILE)");
}

std::uint16_t parse_port(const std::string& spec, std::string_view text) {
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value > 65535)
        bad_spec(spec, "port '" + std::string(text) + "' is not a number from 0 to 65535");
    return static_cast<std::uint16_t>(value);
}

} // namespace

DeviceSpec parse_spec(const std::string& spec) {
    DeviceSpec out;
    out.text = spec;
    if (spec == "stdin" || spec == "-") {
        out.kind = DeviceKind::stdin_stream;
        return out;
    }
    const std::size_t colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
    const std::string rest = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
    if (kind == "replay") {
        if (rest.empty()) bad_spec(spec, "replay needs a file");
        out.kind = DeviceKind::replay;
        out.path = rest;
        return out;
    }
    if (kind == "udp" || kind == "osc") {
        out.kind = kind == "udp" ? DeviceKind::udp : DeviceKind::osc;
        if (rest.empty()) bad_spec(spec, kind + " needs a port");
        const std::size_t last = rest.rfind(':');
        if (last == std::string::npos) {
            out.host = "127.0.0.1";
            out.port = parse_port(spec, rest);
            return out;
        }
        out.host = rest.substr(0, last);
        if (out.host.size() >= 2 && out.host.front() == '[' && out.host.back() == ']')
            out.host = out.host.substr(1, out.host.size() - 2);
        if (out.host.empty()) bad_spec(spec, "empty host");
        out.port = parse_port(spec, std::string_view(rest).substr(last + 1));
        return out;
    }
    if (kind == "spacemouse") {
        out.kind = DeviceKind::spacemouse;
        if (colon == std::string::npos) return out;
        std::size_t value = 0;
        const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
        if (rest.empty() || ec != std::errc() || end != rest.data() + rest.size())
            bad_spec(spec, "spacemouse index '" + rest + "' is not a number (0 = the first connected)");
        out.index = value;
        return out;
    }
    if (kind == "survive-rec") {
        if (rest.empty()) bad_spec(spec, "survive-rec needs a file");
        out.kind = DeviceKind::survive_rec;
        out.path = rest;
        return out;
    }
    bad_spec(spec, spec.empty() ? "empty spec" : "unknown device kind '" + kind + "'");
}

TrackSpec parse_track_spec(const std::string& text) {
    const std::size_t eq = text.find('=');
    if (eq == 0 || eq == std::string::npos)
        throw SpecError("track '" + text + "': expected ID=SPEC, e.g. left=udp:9000");
    return {text.substr(0, eq), parse_spec(text.substr(eq + 1))};
}

std::vector<DeviceEntry> enumerate() {
    return {
        {"replay:FILE", "a take (smd-take/1) or capture (smd-stream/1) played back at --speed"},
        {"stdin", "smd-stream/1 JSON Lines on standard input"},
        {"udp:HOST:PORT", "smd-stream/1 JSON Lines in UDP datagrams bound to HOST (udp:PORT: 127.0.0.1)"},
        {"osc:HOST:PORT", "OSC trackers (/tracking/trackers/N/position, /rotation) over UDP (osc:PORT: 127.0.0.1)"},
        {"spacemouse[:N]", "a 3Dconnexion SpaceMouse over USB (libusb), integrated into a pose"},
        {"survive-rec:FILE", "a libsurvive recording (POSE lines, plain or gzip) played back at --speed"},
    };
}

std::unique_ptr<Device> open_device(const std::string& spec, const OpenOptions& options) {
    const DeviceSpec parsed = parse_spec(spec);
    switch (parsed.kind) {
    case DeviceKind::replay: return detail::open_replay(parsed, options);
    case DeviceKind::stdin_stream: return detail::open_stdin(parsed);
    case DeviceKind::udp: return detail::open_udp(parsed);
    case DeviceKind::osc: return detail::open_osc(parsed);
    case DeviceKind::spacemouse: return detail::open_spacemouse(parsed);
    case DeviceKind::survive_rec: return detail::open_survive_rec(parsed, options);
    }
    bad_spec(spec, "unknown device kind");
}

Device::~Device() = default;

void Device::start(Clock::time_point origin) {
    if (m_state != DeviceState::opened) return;
    try {
        on_start(origin);
        m_state = DeviceState::running;
    } catch (const std::exception& e) {
        m_state = DeviceState::failed;
        m_error = e.what();
    }
}

std::size_t Device::read(std::vector<DeviceSample>& out) {
    if (m_state != DeviceState::running) return 0;
    const std::size_t before = out.size();
    try {
        if (!on_read(out, Clock::now())) m_state = DeviceState::ended;
    } catch (const std::exception& e) {
        m_state = DeviceState::failed;
        m_error = e.what();
    }
    const std::size_t added = out.size() - before;
    m_counters.samples += added;
    return added;
}

void Device::stop() {
    if (m_state == DeviceState::running) m_state = DeviceState::ended;
    on_stop();
}

} // namespace smd::devices
