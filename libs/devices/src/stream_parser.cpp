// Incremental smd-stream/1 JSON Lines parser (stream_parser.hpp): the ingestion side of the format
// that libs/smd's format_stream_header / format_stream_record write. Unlike smd::parse_stream, which
// reads a whole file and rejects it on the first bad line, a live stream skips and counts bad lines.
// Every line goes through the project's one JSON lexer (smd/internal/json_reader.hpp): records are
// pulled straight into a sample (no document tree, no allocation once warm), headers are built as a
// bounded document. What a live sender can make us hold is bounded (the header's limits).
#include <smd/devices/stream_parser.hpp>

#include <smd/units.hpp>
#include <smd/validate.hpp>

#include <smd/internal/json.hpp>

#include <cmath>
#include <utility>

namespace smd::devices {

namespace {

using json::Json;

// Nesting as deep as the file readers allow (a capture's header is re-read by smd::parse_stream when
// a journal is recovered, and its extras end up at the same depth in the take); a string can be no
// longer than the line that holds it.
constexpr json::Limits kLineLimits{json::kMaxDepth, StreamParser::kMaxLineBytes};

// At most this many bytes of a sender's text in a warning.
constexpr std::size_t kExcerptBytes = 40;

// The first bytes of `text` for a message, cut at a UTF-8 character boundary.
std::string excerpt(std::string_view text) {
    if (text.size() <= kExcerptBytes) return std::string(text);
    std::size_t n = kExcerptBytes;
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80)
        --n;
    return std::string(text.substr(0, n)) + "...";
}

// A record's members as the lexer reads them.
struct RecordFields {
    bool track = false;
    bool t = false;
    bool p = false;
    bool q = false;
    bool header = false; // a "format" member: the line is a header
};

} // namespace

StreamParser::StreamParser(std::string source, bool strict) : m_source(std::move(source)), m_strict(strict) {}

void StreamParser::reset() {
    m_pending.clear();
    m_discarding = false;
    m_tracks.clear();
    m_rate_hz = 0.0;
    m_device.clear();
    m_units_per_metre = 1.0;
    m_line = 0;
    m_headers = 0;
    m_header_changes = 0;
    m_last_header.clear();
    m_revision = 0;
    m_records = 0;
    m_malformed = 0;
    m_warnings.clear();
}

void StreamParser::push(std::string_view bytes, Clock::time_point arrival, std::vector<DeviceSample>& out) {
    std::size_t start = 0;
    while (start < bytes.size()) {
        const std::size_t end = bytes.find('\n', start);
        if (end == std::string_view::npos) {
            hold(bytes.substr(start));
            return;
        }
        const std::string_view piece = bytes.substr(start, end - start);
        start = end + 1;
        if (m_discarding) {
            m_discarding = false;
            overlong();
        } else if (m_pending.empty()) {
            if (piece.size() > kMaxLineBytes)
                overlong();
            else
                parse_line(piece, arrival, out);
        } else if (m_pending.size() + piece.size() > kMaxLineBytes) {
            m_pending.clear();
            overlong();
        } else {
            m_pending.append(piece);
            const std::string line = std::exchange(m_pending, std::string());
            parse_line(line, arrival, out);
        }
    }
}

void StreamParser::finish(Clock::time_point arrival, std::vector<DeviceSample>& out) {
    if (m_discarding) {
        m_discarding = false;
        return overlong();
    }
    if (m_pending.empty()) return;
    const std::string line = std::exchange(m_pending, std::string());
    parse_line(line, arrival, out);
}

void StreamParser::hold(std::string_view part) {
    if (m_discarding) return;
    if (m_pending.size() + part.size() > kMaxLineBytes) {
        // The line is refused already: nothing more of it is kept, up to its end.
        std::string().swap(m_pending);
        m_discarding = true;
        return;
    }
    m_pending.append(part);
}

void StreamParser::limit_times(double max_t, std::string why) {
    m_max_t = max_t;
    m_max_t_why = std::move(why);
}

void StreamParser::overlong() {
    ++m_line;
    reject("line longer than " + std::to_string(kMaxLineBytes) + " bytes");
}

void StreamParser::reject(const std::string& message) {
    if (m_strict) throw Error(Location{m_source, m_line, {}, {}}, message);
    ++m_malformed;
    if (m_warnings.size() < DeviceCounters::kMaxWarnings)
        m_warnings.push_back(format_location(Location{m_source, m_line, {}, {}}) + ": " + message + " (line skipped)");
}

void StreamParser::reject(const Error& error) {
    const Location& at = error.location();
    const bool syntax = error.message().rfind("syntax error", 0) == 0;
    std::string place = syntax ? std::string() : at.where; // the JSON pointer of the value, if any
    if (at.column) place += (place.empty() ? "column " : ", column ") + std::to_string(*at.column);
    reject((syntax ? "not JSON: " : "") + error.message() + (place.empty() ? "" : " (at " + place + ")"));
}

std::optional<std::uint32_t> StreamParser::track_index(std::string_view id) {
    // Few tracks: a linear scan beats a map and allocates nothing per record.
    for (std::size_t i = 0; i < m_tracks.size(); ++i)
        if (m_tracks[i].id == id) return static_cast<std::uint32_t>(i);
    if (m_tracks.size() >= kMaxTracks) return std::nullopt;
    m_tracks.push_back(TrackInfo{std::string(id), {}, {}});
    ++m_revision;
    return static_cast<std::uint32_t>(m_tracks.size() - 1);
}

void StreamParser::parse_line(std::string_view line, Clock::time_point arrival, std::vector<DeviceSample>& out) {
    ++m_line;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) return;
    double t = 0.0;
    double p[3] = {};
    double q[4] = {};
    RecordFields seen;
    try {
        // No source: the reader's errors are reported with ours (reject), and a name longer than the
        // small-string buffer would cost an allocation a line.
        json::Reader reader(line, std::string(), m_line, kLineLimits);
        if (reader.peek() != json::Kind::object) return reject("not a JSON object");
        reader.begin_object();
        std::string_view key;
        while (reader.next_member(key)) {
            if (key == "format") {
                seen.header = true;
                break;
            }
            if (key == "track") {
                if (reader.peek() != json::Kind::string) return reject("record without a \"track\" name");
                m_track_buffer.assign(reader.string());
                seen.track = true;
            } else if (key == "t") {
                if (reader.peek() != json::Kind::number) return reject("record without a finite time \"t\"");
                t = reader.number();
                seen.t = true;
            } else if (key == "p" || key == "q") {
                const bool position = key == "p";
                const json::Kind kind = reader.peek();
                const json::Reader::RowResult row =
                    kind == json::Kind::array ? reader.number_row(position ? p : q, position ? 3 : 4)
                                              : json::Reader::RowResult{};
                if (kind != json::Kind::array || row.bad_entry || row.count != (position ? 3U : 4U))
                    return reject(position ? "record: \"p\" is not [x, y, z] (3 finite numbers)"
                                           : "record: \"q\" is not [w, x, y, z] (4 finite numbers)");
                (position ? seen.p : seen.q) = true;
            } else {
                reader.skip();
            }
        }
        if (!seen.header) reader.finish();
    } catch (const Error& e) {
        return reject(e);
    }
    if (seen.header) return parse_header(line);
    if (!seen.track || m_track_buffer.empty()) return reject("record without a \"track\" name");
    if (!seen.t) return reject("record without a finite time \"t\"");
    if (!seen.p) return reject("record: \"p\" is not [x, y, z] (3 finite numbers)");
    if (!seen.q) return reject("record: \"q\" is not [w, x, y, z] (4 finite numbers)");
    add_record(m_track_buffer, t, p, q, arrival, out);
}

void StreamParser::parse_header(std::string_view line) {
    // A header repeated as it was (senders re-send theirs for late listeners) changes nothing.
    if (m_headers > 0 && line == m_last_header) {
        ++m_headers;
        return;
    }
    Json header;
    try {
        json::Reader reader(line, std::string(), m_line, kLineLimits);
        header = json::build<Json>(reader);
        reader.finish();
    } catch (const Error& e) {
        return reject(e);
    }
    const auto format = header.find("format");
    if (format == header.end() || !format->is_string() || format->get_ref<const std::string&>() != "smd-stream/1")
        return reject("header of an unknown format (expected \"smd-stream/1\")");
    if (m_header_changes >= kMaxHeaderChanges)
        return reject("header: the stream changed its header " + std::to_string(kMaxHeaderChanges) +
                      " times already (a live stream may not change it again)");

    // Everything is checked before anything is applied: a rejected header changes nothing.
    double rate_hz = m_rate_hz;
    if (const auto rate = header.find("rate_hz"); rate != header.end()) {
        if (!rate->is_number() || !(rate->get<double>() > 0.0) || !std::isfinite(rate->get<double>()))
            return reject("header: rate_hz is not a positive number");
        rate_hz = rate->get<double>();
    }
    double units_per_metre = m_units_per_metre;
    if (const auto units = header.find("units"); units != header.end()) {
        if (!units->is_string()) return reject("header: units is not a string");
        try {
            // Units per metre, then divide: the arithmetic of smd::parse_stream, so both read the same bits.
            units_per_metre = 1.0 / metres_per_unit(units->get<std::string>());
        } catch (const Error& e) {
            return reject("header: " + e.message());
        }
    }
    std::vector<TrackInfo> entries;
    std::vector<bool> has_character; // per entry: it names a character (else the track keeps its own)
    if (const auto tracks = header.find("tracks"); tracks != header.end() && tracks->is_array()) {
        std::size_t added = 0;
        for (const Json& entry : *tracks) {
            const auto id = entry.is_object() ? entry.find("id") : entry.end();
            if (!entry.is_object() || id == entry.end() || !id->is_string() || id->get_ref<const std::string&>().empty())
                return reject("header: a track without an id");
            TrackInfo info{id->get<std::string>(), {}, {}};
            bool character = false;
            if (info.id.size() > kMaxTrackIdBytes)
                return reject("header: track id '" + excerpt(info.id) + "' is longer than " +
                              std::to_string(kMaxTrackIdBytes) + " bytes");
            Json extras = Json::object();
            for (const auto& [key, member] : entry.items()) {
                if (key == "id") continue;
                if (key == "character" && member.is_string()) {
                    info.character = member.get<std::string>();
                    character = true;
                } else {
                    extras[key] = member;
                }
            }
            // Bounded by the reader's depth limit: the writers recurse on what they keep verbatim.
            if (!extras.empty()) info.extra_json = json::compact(extras);
            const auto known = [&](const std::string& name) {
                for (const TrackInfo& track : m_tracks)
                    if (track.id == name) return true;
                for (const TrackInfo& earlier : entries)
                    if (earlier.id == name) return true;
                return false;
            };
            if (!known(info.id)) ++added;
            entries.push_back(std::move(info));
            has_character.push_back(character);
        }
        if (m_tracks.size() + added > kMaxTracks)
            return reject("header: " + std::to_string(m_tracks.size() + added) + " tracks (a live stream has at most " +
                          std::to_string(kMaxTracks) + ")");
    }

    ++m_headers;
    ++m_header_changes;
    ++m_revision;
    m_last_header.assign(line);
    m_rate_hz = rate_hz;
    m_units_per_metre = units_per_metre;
    if (const auto device = header.find("device"); device != header.end() && device->is_string())
        m_device = device->get<std::string>();
    for (std::size_t i = 0; i < entries.size(); ++i) {
        TrackInfo& entry = entries[i];
        TrackInfo& info = m_tracks[*track_index(entry.id)]; // room checked above
        if (has_character[i]) info.character = std::move(entry.character);
        // Members an earlier header gave stay unless this one gives others: as before, a header
        // entry without extras leaves them.
        if (!entry.extra_json.empty()) info.extra_json = std::move(entry.extra_json);
    }
}

void StreamParser::add_record(std::string_view id, double t, const double* p, const double* q,
                              Clock::time_point arrival, std::vector<DeviceSample>& out) {
    if (t > m_max_t) return reject("record: t = " + json::number(t) + " s " + m_max_t_why);
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))
        return reject("record: quaternion norm " + std::to_string(norm) + " is not within 0.05 of 1");
    if (id.size() > kMaxTrackIdBytes)
        return reject("record: track id '" + excerpt(id) + "' is longer than " + std::to_string(kMaxTrackIdBytes) +
                      " bytes");
    const std::optional<std::uint32_t> track = track_index(id);
    if (!track)
        return reject("record: track '" + excerpt(id) + "' would be track " + std::to_string(kMaxTracks + 1) +
                      " (a live stream has at most " + std::to_string(kMaxTracks) + ")");
    DeviceSample s;
    s.track = *track;
    s.sample.t = t;
    s.sample.p = glm::dvec3(p[0], p[1], p[2]);
    if (m_units_per_metre != 1.0) s.sample.p /= m_units_per_metre;
    s.sample.q = glm::dquat(q[0], q[1], q[2], q[3]);
    s.arrival = arrival;
    out.push_back(s);
    ++m_records;
}

} // namespace smd::devices
