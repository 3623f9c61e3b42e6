// Incremental smd-stream/1 JSON Lines parser (stream_parser.hpp): the ingestion side of the format
// that libs/smd's format_stream_header / format_stream_record write. Unlike smd::parse_stream, which
// reads a whole file and rejects it on the first bad line, a live stream skips and counts bad lines.
#include <smd/devices/stream_parser.hpp>

#include <smd/units.hpp>
#include <smd/validate.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <utility>

namespace smd::devices {

namespace {

using Json = nlohmann::json;

// Reads n finite numbers from `value` into out; false when it is not such an array.
bool numbers(const Json& value, double* out, std::size_t n) {
    if (!value.is_array() || value.size() != n) return false;
    for (std::size_t i = 0; i < n; ++i) {
        if (!value[i].is_number()) return false;
        out[i] = value[i].get<double>();
        if (!std::isfinite(out[i])) return false;
    }
    return true;
}

// The fast path: a record in the exact shape format_stream_record writes (members track, t, p, q
// in that order, a plain track name, JSON whitespace anywhere) is read without building a DOM, at a
// fraction of the cost; anything else returns false and takes nlohmann's path. Numbers must follow
// JSON's grammar and are converted by std::from_chars, correctly rounded like strtod, so both paths
// give the same bits.
class FastRecord {
public:
    explicit FastRecord(std::string_view text) : m_p(text.data()), m_end(text.data() + text.size()) {}

    bool parse(std::string_view& track, double& t, double* p, double* q) {
        return symbol('{') && key("track") && string(track) && symbol(',') && key("t") && number(t) && symbol(',') &&
               key("p") && array(p, 3) && symbol(',') && key("q") && array(q, 4) && symbol('}') &&
               (skip(), m_p == m_end);
    }

private:
    void skip() {
        while (m_p != m_end && (*m_p == ' ' || *m_p == '\t' || *m_p == '\r' || *m_p == '\n'))
            ++m_p;
    }
    bool symbol(char c) {
        skip();
        if (m_p == m_end || *m_p != c) return false;
        ++m_p;
        return true;
    }
    bool string(std::string_view& out) {
        skip();
        if (m_p == m_end || *m_p != '"') return false;
        const char* start = ++m_p;
        while (m_p != m_end && *m_p != '"') {
            if (*m_p == '\\' || static_cast<unsigned char>(*m_p) < 0x20) return false; // escapes: the slow path
            ++m_p;
        }
        if (m_p == m_end) return false;
        out = std::string_view(start, static_cast<std::size_t>(m_p - start));
        ++m_p;
        return true;
    }
    bool key(std::string_view name) {
        std::string_view found;
        return string(found) && found == name && symbol(':');
    }
    static bool digit(char c) { return c >= '0' && c <= '9'; }
    bool number(double& out) {
        skip();
        const char* start = m_p;
        const char* c = m_p;
        if (c != m_end && *c == '-') ++c;
        if (c == m_end) return false;
        if (*c == '0') {
            ++c;
        } else if (digit(*c)) {
            while (c != m_end && digit(*c))
                ++c;
        } else {
            return false;
        }
        if (c != m_end && *c == '.') {
            ++c;
            if (c == m_end || !digit(*c)) return false;
            while (c != m_end && digit(*c))
                ++c;
        }
        if (c != m_end && (*c == 'e' || *c == 'E')) {
            ++c;
            if (c != m_end && (*c == '+' || *c == '-')) ++c;
            if (c == m_end || !digit(*c)) return false;
            while (c != m_end && digit(*c))
                ++c;
        }
        const auto [end, ec] = std::from_chars(start, c, out);
        if (ec != std::errc() || end != c || !std::isfinite(out)) return false;
        m_p = c;
        return true;
    }
    bool array(double* out, std::size_t n) {
        if (!symbol('[')) return false;
        for (std::size_t i = 0; i < n; ++i)
            if ((i > 0 && !symbol(',')) || !number(out[i])) return false;
        return symbol(']');
    }

    const char* m_p;
    const char* m_end;
};

} // namespace

StreamParser::StreamParser(std::string source, bool strict) : m_source(std::move(source)), m_strict(strict) {}

void StreamParser::reset() {
    m_pending.clear();
    m_tracks.clear();
    m_rate_hz = 0.0;
    m_device.clear();
    m_units_per_metre = 1.0;
    m_line = 0;
    m_headers = 0;
    m_records = 0;
    m_malformed = 0;
    m_warnings.clear();
}

void StreamParser::push(std::string_view bytes, Clock::time_point arrival, std::vector<DeviceSample>& out) {
    std::size_t start = 0;
    while (start < bytes.size()) {
        const std::size_t end = bytes.find('\n', start);
        if (end == std::string_view::npos) {
            m_pending.append(bytes.substr(start));
            return;
        }
        if (m_pending.empty()) {
            parse_line(bytes.substr(start, end - start), arrival, out);
        } else {
            m_pending.append(bytes.substr(start, end - start));
            const std::string line = std::exchange(m_pending, std::string());
            parse_line(line, arrival, out);
        }
        start = end + 1;
    }
}

void StreamParser::finish(Clock::time_point arrival, std::vector<DeviceSample>& out) {
    if (m_pending.empty()) return;
    const std::string line = std::exchange(m_pending, std::string());
    parse_line(line, arrival, out);
}

void StreamParser::reject(const std::string& message) {
    if (m_strict) throw Error(Location{m_source, m_line, {}, {}}, message);
    ++m_malformed;
    if (m_warnings.size() < DeviceCounters::kMaxWarnings)
        m_warnings.push_back(format_location(Location{m_source, m_line, {}, {}}) + ": " + message + " (line skipped)");
}

std::uint32_t StreamParser::track_index(std::string_view id) {
    // Few tracks: a linear scan beats a map and allocates nothing per record.
    for (std::size_t i = 0; i < m_tracks.size(); ++i)
        if (m_tracks[i].id == id) return static_cast<std::uint32_t>(i);
    m_tracks.push_back(TrackInfo{std::string(id), {}, {}});
    return static_cast<std::uint32_t>(m_tracks.size() - 1);
}

void StreamParser::parse_line(std::string_view line, Clock::time_point arrival, std::vector<DeviceSample>& out) {
    ++m_line;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) return;
    std::string_view fast_track;
    double fast_t = 0.0;
    double pv[3];
    double qv[4];
    if (FastRecord(line).parse(fast_track, fast_t, pv, qv) && !fast_track.empty())
        return add_record(fast_track, fast_t, pv, qv, arrival, out);
    const Json value = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) return reject("not JSON");
    if (!value.is_object()) return reject("not a JSON object");

    if (const auto format = value.find("format"); format != value.end()) {
        if (!format->is_string() || format->get<std::string>() != "smd-stream/1")
            return reject("header of an unknown format (expected \"smd-stream/1\")");
        ++m_headers;
        if (const auto rate = value.find("rate_hz"); rate != value.end()) {
            if (!rate->is_number() || !(rate->get<double>() > 0.0) || !std::isfinite(rate->get<double>()))
                return reject("header: rate_hz is not a positive number");
            m_rate_hz = rate->get<double>();
        }
        if (const auto device = value.find("device"); device != value.end() && device->is_string())
            m_device = device->get<std::string>();
        if (const auto units = value.find("units"); units != value.end()) {
            if (!units->is_string()) return reject("header: units is not a string");
            try {
                // Units per metre, then divide: the arithmetic of smd::parse_stream, so both read the same bits.
                m_units_per_metre = 1.0 / metres_per_unit(units->get<std::string>());
            } catch (const Error& e) {
                return reject("header: " + e.message());
            }
        }
        if (const auto tracks = value.find("tracks"); tracks != value.end() && tracks->is_array()) {
            for (const Json& entry : *tracks) {
                const auto id = entry.is_object() ? entry.find("id") : entry.end();
                if (!entry.is_object() || id == entry.end() || !id->is_string() || id->get<std::string>().empty())
                    return reject("header: a track without an id");
                TrackInfo& info = m_tracks[track_index(id->get<std::string>())];
                Json extras = Json::object();
                for (const auto& [key, member] : entry.items()) {
                    if (key == "id") continue;
                    if (key == "character" && member.is_string())
                        info.character = member.get<std::string>();
                    else
                        extras[key] = member;
                }
                if (!extras.empty()) info.extra_json = extras.dump();
            }
        }
        return;
    }

    const auto track = value.find("track");
    if (track == value.end() || !track->is_string() || track->get_ref<const std::string&>().empty())
        return reject("record without a \"track\" name");
    const auto t = value.find("t");
    if (t == value.end() || !t->is_number() || !std::isfinite(t->get<double>()))
        return reject("record without a finite time \"t\"");
    const auto p = value.find("p");
    if (p == value.end() || !numbers(*p, pv, 3)) return reject("record: \"p\" is not [x, y, z] (3 finite numbers)");
    const auto q = value.find("q");
    if (q == value.end() || !numbers(*q, qv, 4)) return reject("record: \"q\" is not [w, x, y, z] (4 finite numbers)");
    add_record(track->get_ref<const std::string&>(), t->get<double>(), pv, qv, arrival, out);
}

void StreamParser::add_record(std::string_view id, double t, const double* p, const double* q,
                              Clock::time_point arrival, std::vector<DeviceSample>& out) {
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))
        return reject("record: quaternion norm " + std::to_string(norm) + " is not within 0.05 of 1");
    DeviceSample s;
    s.track = track_index(id);
    s.sample.t = t;
    s.sample.p = glm::dvec3(p[0], p[1], p[2]);
    if (m_units_per_metre != 1.0) s.sample.p /= m_units_per_metre;
    s.sample.q = glm::dquat(q[0], q[1], q[2], q[3]);
    s.arrival = arrival;
    out.push_back(s);
    ++m_records;
}

} // namespace smd::devices
