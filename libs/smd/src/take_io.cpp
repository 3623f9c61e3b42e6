// Reader and writer of takes, format smd-take/1 (DESIGN §4): several synchronized 6-DoF tracks,
// rows [t, x, y, z, qw, qx, qy, qz] or, with "orientation": "euler-zyx", [t, x, y, z, θ, φ, γ]
// (thesis eq. 4.3). Positions are converted to metres on load; unknown members are kept verbatim.
// The writer emits one sample row a line so that takes stay readable and diffable.
#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>
#include <smd/units.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <algorithm>
#include <iterator>
#include <optional>

namespace smd {

namespace {

using json::Json;

constexpr std::string_view kTakeFormat = "smd-take/1";


// Positions are divided by units-per-metre (exactly 100 or 1000) rather than multiplied by 0.01:
// the division is correctly rounded, so "10" cm is exactly 0.1 m.
double units_per_metre(std::string_view unit, const json::Reader& reader, std::size_t at) {
    try {
        return 1.0 / metres_per_unit(std::string(unit));
    } catch (const Error& e) {
        reader.fail_at(at, e.message(), "member 'units'");
    }
}

std::string read_string(json::Reader& reader, const std::string& where) {
    reader.expect(json::Kind::String, where);
    return std::string(reader.string());
}

// Rows are streamed straight into the track's samples (no document tree). The orientation member
// may come after the samples, so a row is stored as read — q holds [qw, qx, qy, qz] or
// [θ, φ, γ, 0] — and converted when the track is complete; the first row of each length that the
// orientation could refuse is remembered with its place.
struct RowShapes {
    std::optional<std::size_t> first_not_8; // sample index
    std::size_t not_8_offset = 0;
    std::size_t not_8_length = 0;
    std::optional<std::size_t> first_not_7;
    std::size_t not_7_offset = 0;
    std::size_t not_7_length = 0;
};

void read_samples(json::Reader& reader, Track& track, const std::string& name, RowShapes& shapes) {
    reader.expect(json::Kind::Array, json::member_where(name, "samples"));
    const std::size_t array_start = reader.offset();
    reader.begin_array();
    double row[8] = {};
    std::size_t i = 0;
    for (; reader.next_element(); ++i) {
        if (i == 64) {
            // Reserve from the size of the first rows and what is left of the text: one allocation
            // for a single-track take instead of doubling (the peak of the growth is 1.5 times the
            // samples); a take with several tracks gives the spare capacity back below.
            const double per_row = static_cast<double>(reader.offset() - array_start) / 64.0;
            const double left = static_cast<double>(reader.text().size() - reader.offset());
            track.samples.reserve(64 + static_cast<std::size_t>(left / std::max(per_row, 17.0) * 1.02));
        }
        const std::size_t row_start = reader.offset();
        if (reader.peek() != json::Kind::Array)
            reader.fail(std::string("expected a row of numbers [t, x, y, z, qw, qx, qy, qz], got no array"),
                        name + ", sample " + std::to_string(i));
        const json::Reader::RowResult read = reader.number_row(row, 8);
        if (read.bad_entry) {
            const std::string_view raw = reader.skip();
            reader.fail_at(read.bad_offset,
                           "entry " + std::to_string(*read.bad_entry) + " is not a number (" +
                               std::string(raw.substr(0, 40)) + (raw.size() > 40 ? "…" : "") + ")",
                           name + ", sample " + std::to_string(i));
        }
        const std::size_t k = read.count;
        if (k != 8 && !shapes.first_not_8) {
            shapes.first_not_8 = i;
            shapes.not_8_offset = row_start;
            shapes.not_8_length = k;
        }
        if (k != 7 && !shapes.first_not_7) {
            shapes.first_not_7 = i;
            shapes.not_7_offset = row_start;
            shapes.not_7_length = k;
        }
        Sample& s = track.samples.emplace_back();
        s.t = row[0];
        s.p = glm::dvec3(row[1], row[2], row[3]);
        s.q = glm::dquat(row[4], row[5], row[6], k >= 8 ? row[7] : 0.0);
    }
    if (track.samples.capacity() > track.samples.size() + track.samples.size() / 4 + 1024)
        track.samples.shrink_to_fit();
}

Track read_track(json::Reader& reader, std::size_t index) {
    const std::string at = json::indexed("tracks", index);
    reader.expect(json::Kind::Object, at);
    const std::size_t track_start = reader.offset();
    reader.begin_object();
    Track track;
    bool has_id = false;
    bool has_samples = false;
    std::string orientation = "quaternion";
    std::size_t orientation_at = 0;
    RowShapes shapes;
    Json extras = Json::object();
    std::string_view key;
    auto name = [&] { return track.id.empty() ? at : "track '" + track.id + "'"; };
    while (reader.next_member(key)) {
        if (key == "id") {
            track.id = read_string(reader, json::member_where(at, "id"));
            has_id = true;
        } else if (key == "character") {
            track.character = read_string(reader, json::member_where(name(), "character"));
        } else if (key == "orientation") {
            orientation_at = reader.offset();
            orientation = read_string(reader, json::member_where(name(), "orientation"));
        } else if (key == "samples") {
            has_samples = true;
            read_samples(reader, track, name(), shapes);
        } else {
            std::string member(key);
            extras[member] = json::build<Json>(reader);
        }
    }
    if (!has_id) reader.fail_at(track_start, "missing member 'id'", at);
    const bool euler = orientation == "euler-zyx";
    if (!euler && orientation != "quaternion")
        reader.fail_at(orientation_at, "unknown orientation '" + orientation + "' (expected quaternion or euler-zyx)",
                       json::member_where(name(), "orientation"));
    if (!has_samples) reader.fail_at(track_start, "missing member 'samples'", name());
    const auto& bad = euler ? shapes.first_not_7 : shapes.first_not_8;
    if (bad) {
        const std::size_t length = euler ? shapes.not_7_length : shapes.not_8_length;
        reader.fail_at(euler ? shapes.not_7_offset : shapes.not_8_offset,
                       std::string("expected a row of ") + (euler ? "7" : "8") + " numbers " +
                           (euler ? "[t, x, y, z, theta, phi, gamma]" : "[t, x, y, z, qw, qx, qy, qz]") + ", got " +
                           std::to_string(length) + " values",
                       name() + ", sample " + std::to_string(*bad));
    }
    if (euler)
        for (Sample& s : track.samples)
            s.q = quat_from_euler_zyx(s.q.w, s.q.x, s.q.y);
    if (!extras.empty()) track.extra_json = json::compact(extras);
    return track;
}

} // namespace

Take parse_take(std::string_view text, const std::string& source, const ValidateOptions& options) {
    json::Reader reader(text, source, {}, json::Limits{json::kMaxDepth});
    if (reader.peek() != json::Kind::Object)
        reader.fail("expected a JSON object with \"format\": \"" + std::string(kTakeFormat) + "\", got " +
                        json::kind_name(reader.peek()),
                    "");
    reader.begin_object();
    Take take;
    bool has_format = false;
    bool has_rate = false;
    bool has_tracks = false;
    double per_metre = 1.0;
    Json extras = Json::object();
    std::string_view key;
    while (reader.next_member(key)) {
        if (key == "format") {
            const std::size_t at = reader.offset();
            const std::string declared = read_string(reader, "member 'format'");
            if (declared != kTakeFormat) {
                if (declared.rfind("smd-take/", 0) == 0)
                    reader.fail_at(at, "unknown format version '" + declared + "' (this build reads " +
                                           std::string(kTakeFormat) + ")", "");
                reader.fail_at(at, "format is '" + declared + "', expected " + std::string(kTakeFormat), "");
            }
            has_format = true;
        } else if (key == "rate_hz") {
            reader.expect(json::Kind::Number, "member 'rate_hz'");
            take.rate_hz = reader.number();
            has_rate = true;
        } else if (key == "units") {
            const std::size_t at = reader.offset();
            per_metre = units_per_metre(read_string(reader, "member 'units'"), reader, at);
        } else if (key == "device") {
            take.device = read_string(reader, "member 'device'");
        } else if (key == "tracks") {
            reader.expect(json::Kind::Array, "member 'tracks'");
            reader.begin_array();
            has_tracks = true;
            for (std::size_t i = 0; reader.next_element(); ++i)
                take.tracks.push_back(read_track(reader, i));
        } else {
            std::string member(key);
            extras[member] = json::build<Json>(reader);
        }
    }
    reader.finish();
    const Location top{source, {}, {}, {}};
    if (!has_format) throw Error(top, "missing member 'format'");
    if (!has_rate) throw Error(top, "missing member 'rate_hz'");
    if (!has_tracks) throw Error(top, "missing member 'tracks'");
    if (per_metre != 1.0)
        for (Track& track : take.tracks)
            for (Sample& s : track.samples)
                s.p /= per_metre;
    if (!extras.empty()) take.extra_json = json::compact(extras);
    validate_take(take, source, options);
    return take;
}

Take read_take(const std::string& path, const ValidateOptions& options) {
    return parse_take(internal::FileText(path).view(), display_name(path), options);
}

std::string format_take(const Take& take) {
    using json::number;
    using json::quote;
    std::string out = "{\n";
    out += "  \"format\": " + quote(kTakeFormat) + ",\n";
    out += "  \"rate_hz\": " + number(take.rate_hz) + ",\n";
    out += "  \"units\": \"m\",\n";
    if (!take.device.empty()) out += "  \"device\": " + quote(take.device) + ",\n";
    static constexpr std::string_view known_top[] = {"format", "rate_hz", "units", "device", "tracks"};
    const Json extras = json::parse_extras(take.extra_json, "take extra_json");
    for (const auto& [key, value] : extras.items()) {
        if (std::find(std::begin(known_top), std::end(known_top), key) != std::end(known_top)) continue;
        out += "  " + quote(key) + ": " + json::pretty(value, 2) + ",\n";
    }
    out += "  \"tracks\": [";
    for (std::size_t i = 0; i < take.tracks.size(); ++i) {
        const Track& track = take.tracks[i];
        out += i == 0 ? "\n" : ",\n";
        out += "    {\n";
        out += "      \"id\": " + quote(track.id) + ",\n";
        if (!track.character.empty()) out += "      \"character\": " + quote(track.character) + ",\n";
        static constexpr std::string_view known_track[] = {"id", "character", "orientation", "samples"};
        const Json track_extras = json::parse_extras(track.extra_json, "track '" + track.id + "' extra_json");
        for (const auto& [key, value] : track_extras.items()) {
            if (std::find(std::begin(known_track), std::end(known_track), key) != std::end(known_track)) continue;
            out += "      " + quote(key) + ": " + json::pretty(value, 6) + ",\n";
        }
        out += "      \"samples\": [";
        for (std::size_t k = 0; k < track.samples.size(); ++k) {
            const Sample& s = track.samples[k];
            out += k == 0 ? "\n        [" : ",\n        [";
            const double row[8] = {s.t, s.p.x, s.p.y, s.p.z, s.q.w, s.q.x, s.q.y, s.q.z};
            for (std::size_t c = 0; c < 8; ++c) {
                if (c > 0) out += ", ";
                out += number(row[c]);
            }
            out += ']';
        }
        out += track.samples.empty() ? "]\n" : "\n      ]\n";
        out += "    }";
    }
    out += take.tracks.empty() ? "]\n" : "\n  ]\n";
    out += "}\n";
    return out;
}

void write_take(const Take& take, const std::string& path) { write_text_atomic(path, format_take(take)); }

} // namespace smd
