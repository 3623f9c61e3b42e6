// Reader and writer of takes, format smd-take/1 (DESIGN §4): several synchronized 6-DoF tracks,
// rows [t, x, y, z, qw, qx, qy, qz] or, with "orientation": "euler-zyx", [t, x, y, z, θ, φ, γ]
// (thesis eq. 4.3). Positions are converted to metres on load; unknown members are kept verbatim.
// The writer emits one sample row a line so that takes stay readable and diffable.
#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>
#include <smd/units.hpp>

#include "json_util.hpp"

#include <algorithm>
#include <iterator>

namespace smd {

namespace {

using json::Json;

constexpr std::string_view kTakeFormat = "smd-take/1";


// Positions are divided by units-per-metre (exactly 100 or 1000) rather than multiplied by 0.01:
// the division is correctly rounded, so "10" cm is exactly 0.1 m.
double units_per_metre(const Json& doc, const json::Context& ctx) {
    const Json* units = json::find(doc, "units");
    if (!units) return 1.0;
    const std::string where = "member 'units'";
    const std::string unit = json::get_string(*units, ctx, where);
    try {
        return 1.0 / metres_per_unit(unit);
    } catch (const Error& e) {
        ctx.fail(where, e.message());
    }
}

Track read_track(const Json& value, std::size_t index, double per_metre, const json::Context& ctx) {
    const std::string at = json::indexed("tracks", index);
    json::expect_object(value, ctx, at);
    Track track;
    track.id = json::get_string(json::require(value, "id", ctx, at), ctx, json::member_where(at, "id"));
    const std::string name = track.id.empty() ? at : "track '" + track.id + "'";
    track.character = json::optional_string(value, "character", ctx, name);
    const std::string orientation = json::optional_string(value, "orientation", ctx, name, "quaternion");
    const bool euler = orientation == "euler-zyx";
    if (!euler && orientation != "quaternion")
        ctx.fail(json::member_where(name, "orientation"),
                 "unknown orientation '" + orientation + "' (expected quaternion or euler-zyx)");
    const std::size_t row_length = euler ? 7 : 8;
    const char* row_shape = euler ? "[t, x, y, z, theta, phi, gamma]" : "[t, x, y, z, qw, qx, qy, qz]";

    const Json& samples = json::require(value, "samples", ctx, name);
    json::expect_array(samples, ctx, json::member_where(name, "samples"));
    track.samples.reserve(samples.size());
    double row[8] = {};
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const Json& item = samples[i];
        const std::string where = name + ", sample " + std::to_string(i);
        if (!item.is_array() || item.size() != row_length)
            ctx.fail(where, "expected a row of " + std::to_string(row_length) + " numbers " + row_shape + ", got " +
                                (item.is_array() ? std::to_string(item.size()) + " values" : "no array"));
        for (std::size_t k = 0; k < row_length; ++k) {
            if (!item[k].is_number())
                ctx.fail(where, "entry " + std::to_string(k) + " is not a number (" + json::compact(item[k]) + ")");
            row[k] = item[k].get<double>();
        }
        Sample s;
        s.t = row[0];
        s.p = glm::dvec3(row[1], row[2], row[3]);
        if (per_metre != 1.0) s.p /= per_metre;
        s.q = euler ? quat_from_euler_zyx(row[4], row[5], row[6]) : glm::dquat(row[4], row[5], row[6], row[7]);
        track.samples.push_back(s);
    }
    track.extra_json = json::collect_extras(value, {"id", "character", "orientation", "samples"});
    return track;
}

} // namespace

Take parse_take(std::string_view text, const std::string& source, const ValidateOptions& options) {
    const json::Context ctx(source);
    const Json doc = json::parse_document(text, source);
    json::check_format(doc, ctx, kTakeFormat);
    Take take;
    take.rate_hz = json::get_number(json::require(doc, "rate_hz", ctx, ""), ctx, "member 'rate_hz'");
    const double per_metre = units_per_metre(doc, ctx);
    take.device = json::optional_string(doc, "device", ctx, "");
    const Json& tracks = json::require(doc, "tracks", ctx, "");
    json::expect_array(tracks, ctx, "member 'tracks'");
    take.tracks.reserve(tracks.size());
    for (std::size_t i = 0; i < tracks.size(); ++i)
        take.tracks.push_back(read_track(tracks[i], i, per_metre, ctx));
    take.extra_json = json::collect_extras(doc, {"format", "rate_hz", "units", "device", "tracks"});
    validate_take(take, source, options);
    return take;
}

Take read_take(const std::string& path, const ValidateOptions& options) {
    return parse_take(read_text(path), display_name(path), options);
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
