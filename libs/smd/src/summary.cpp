// Take summaries for smd-info: per track sample count, span, measured rate (from the median sample
// interval, robust to dropped frames), bounding box, path and rotation lengths, speed statistics.
#include <smd/summary.hpp>

#include <smd/arc_length.hpp>
#include <smd/rotation.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

namespace smd {

Statistics statistics(std::vector<double> values) {
    Statistics s;
    if (values.empty()) return s;
    std::sort(values.begin(), values.end());
    const auto quantile = [&values](double q) {
        // Linear interpolation between closest ranks (NumPy's default "linear" method).
        const double pos = q * static_cast<double>(values.size() - 1);
        const auto lo = static_cast<std::size_t>(std::floor(pos));
        const std::size_t hi = std::min(lo + 1, values.size() - 1);
        const double w = pos - static_cast<double>(lo);
        return values[lo] * (1.0 - w) + values[hi] * w;
    };
    s.min = values.front();
    s.max = values.back();
    s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
    s.median = quantile(0.5);
    s.p95 = quantile(0.95);
    return s;
}

namespace {

TrackSummary summarize_track(const Track& track) {
    TrackSummary out;
    out.id = track.id;
    out.character = track.character;
    out.samples = track.samples.size();
    if (track.samples.empty()) return out;
    out.t_begin = track.samples.front().t;
    out.t_end = track.samples.back().t;
    out.duration = out.t_end - out.t_begin;
    out.bbox_min = out.bbox_max = track.samples.front().p;
    for (const Sample& s : track.samples) {
        out.bbox_min = glm::min(out.bbox_min, s.p);
        out.bbox_max = glm::max(out.bbox_max, s.p);
    }
    if (track.samples.size() < 2) return out;

    std::vector<double> intervals, linear, angular;
    intervals.reserve(track.samples.size() - 1);
    linear.reserve(track.samples.size() - 1);
    angular.reserve(track.samples.size() - 1);
    for (std::size_t i = 1; i < track.samples.size(); ++i) {
        const Sample& a = track.samples[i - 1];
        const Sample& b = track.samples[i];
        const double dt = b.t - a.t;
        intervals.push_back(dt);
        if (dt > 0) {
            linear.push_back(glm::length(b.p - a.p) / dt);
            angular.push_back(angle_between(a.q, b.q) / dt);
        }
    }
    const double median_dt = statistics(intervals).median;
    out.measured_rate_hz = median_dt > 0 ? 1.0 / median_dt : 0.0;
    out.path_length = arc_length_translation(track).back();
    out.rotation_length = arc_length_rotation(track).back();
    out.linear_speed = statistics(std::move(linear));
    out.angular_speed = statistics(std::move(angular));
    return out;
}

} // namespace

TakeSummary summarize(const Take& take) {
    TakeSummary out;
    out.rate_hz = take.rate_hz;
    out.device = take.device;
    out.tracks.reserve(take.tracks.size());
    for (const Track& track : take.tracks) out.tracks.push_back(summarize_track(track));
    return out;
}

} // namespace smd

// --- reports -------------------------------------------------------------------------------------

namespace smd {

namespace {

std::string fixed(double value, int digits = 3) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
    return buffer;
}

std::string vec(const glm::dvec3& v) { return "(" + fixed(v.x) + ", " + fixed(v.y) + ", " + fixed(v.z) + ")"; }

nlohmann::json to_json(const Statistics& s) {
    return {{"min", s.min}, {"max", s.max}, {"mean", s.mean}, {"median", s.median}, {"p95", s.p95}};
}

nlohmann::json to_json(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

std::string stats_line(const Statistics& s, const char* unit) {
    return "median " + fixed(s.median) + ", mean " + fixed(s.mean) + ", p95 " + fixed(s.p95) + ", max " +
           fixed(s.max) + " " + unit;
}

} // namespace

std::string report_text(const TakeSummary& summary) {
    std::string out = "take: " + std::to_string(summary.tracks.size()) + " track(s), nominal rate " +
                      fixed(summary.rate_hz, 1) + " Hz";
    if (!summary.device.empty()) out += ", device " + summary.device;
    out += "\n";
    for (const TrackSummary& t : summary.tracks) {
        out += "track '" + t.id + "'";
        if (!t.character.empty()) out += " (character " + t.character + ")";
        out += ": " + std::to_string(t.samples) + " samples, " + fixed(t.t_begin) + " s to " + fixed(t.t_end) +
               " s (" + fixed(t.duration) + " s), measured rate " + fixed(t.measured_rate_hz, 1) + " Hz\n";
        out += "  bounding box " + vec(t.bbox_min) + " to " + vec(t.bbox_max) + " m\n";
        out += "  path " + fixed(t.path_length) + " m, rotation " + fixed(t.rotation_length) + " rad\n";
        out += "  linear speed  " + stats_line(t.linear_speed, "m/s") + "\n";
        out += "  angular speed " + stats_line(t.angular_speed, "rad/s") + "\n";
    }
    return out;
}

std::string report_json(const TakeSummary& summary) {
    nlohmann::json tracks = nlohmann::json::array();
    for (const TrackSummary& t : summary.tracks) {
        tracks.push_back({{"id", t.id},
                          {"character", t.character},
                          {"samples", t.samples},
                          {"t_begin", t.t_begin},
                          {"t_end", t.t_end},
                          {"duration", t.duration},
                          {"measured_rate_hz", t.measured_rate_hz},
                          {"bbox_min", to_json(t.bbox_min)},
                          {"bbox_max", to_json(t.bbox_max)},
                          {"path_length", t.path_length},
                          {"rotation_length", t.rotation_length},
                          {"linear_speed", to_json(t.linear_speed)},
                          {"angular_speed", to_json(t.angular_speed)}});
    }
    const nlohmann::json doc = {{"format", "smd-info/1"}, {"kind", "take"}, {"rate_hz", summary.rate_hz},
                                {"device", summary.device}, {"tracks", tracks}};
    return doc.dump(2) + "\n";
}

std::string report_text(const Library& library) {
    std::string out = "library: " + std::to_string(library.actions.size()) + " action(s), " +
                      std::to_string(library.interactions.size()) + " interaction(s)\n";
    for (const ActionSpec& a : library.actions) {
        std::string flags;
        for (auto [on, name] : {std::pair{a.cyclic, "cyclic"}, {a.in_place, "in-place"}, {a.jumping, "jumping"},
                                {a.loop, "loop"}})
            if (on) flags += std::string(flags.empty() ? " [" : ", ") + name;
        if (!flags.empty()) flags += "]";
        out += "  " + a.name + flags + ": " + a.pattern;
        if (a.clip) out += "  → " + a.clip->file + "#" + a.clip->animation;
        out += "\n";
    }
    for (const InteractionSpec& i : library.interactions)
        out += "  interaction " + i.name + ": " + std::to_string(i.roles.size()) + " role(s), " +
               std::to_string(i.constraints.size()) + " constraint(s)\n";
    return out;
}

std::string report_json(const Library& library) {
    nlohmann::json actions = nlohmann::json::array(), interactions = nlohmann::json::array();
    for (const ActionSpec& a : library.actions)
        actions.push_back({{"name", a.name}, {"pattern", a.pattern}, {"cyclic", a.cyclic}, {"in_place", a.in_place},
                           {"jumping", a.jumping}, {"loop", a.loop}, {"has_clip", a.clip.has_value()}});
    for (const InteractionSpec& i : library.interactions)
        interactions.push_back({{"name", i.name}, {"roles", i.roles.size()}, {"constraints", i.constraints.size()}});
    const nlohmann::json doc = {
        {"format", "smd-info/1"}, {"kind", "library"}, {"actions", actions}, {"interactions", interactions}};
    return doc.dump(2) + "\n";
}

std::string report_text(const ActionList& list) {
    std::string out = "actions: " + std::to_string(list.tracks.size()) + " track(s), " +
                      std::to_string(list.interactions.size()) + " interaction(s)";
    if (!list.take.empty()) out += ", from " + list.take;
    out += "\n";
    for (const TrackActions& t : list.tracks) {
        out += "track '" + t.id + "': " + std::to_string(t.actions.size()) + " segment(s)\n";
        for (const ActionSegment& s : t.actions) {
            out += "  " + fixed(s.t0) + "–" + fixed(s.t1) + " s  " + s.action + " (" + to_string(s.match);
            if (s.match == MatchKind::approximate) out += ", distance " + fixed(s.distance);
            out += ")\n";
        }
    }
    // Each interaction found: its name, its span and its tracks in role order (role k is the k-th).
    for (const InteractionOccurrence& i : list.interactions) {
        out += "interaction '" + i.interaction + "' " + fixed(i.t0) + "–" + fixed(i.t1) + " s:";
        for (std::size_t k = 0; k < i.tracks.size(); ++k)
            out += (k == 0 ? " role " : ", role ") + std::to_string(k) + " '" + i.tracks[k] + "'";
        out += "\n";
    }
    return out;
}

std::string report_json(const ActionList& list) {
    nlohmann::json tracks = nlohmann::json::array(), interactions = nlohmann::json::array();
    for (const TrackActions& t : list.tracks) {
        std::map<std::string, std::size_t> counts;
        for (const ActionSegment& s : t.actions) ++counts[s.action];
        tracks.push_back({{"id", t.id}, {"segments", t.actions.size()}, {"actions", counts}});
    }
    for (const InteractionOccurrence& i : list.interactions)
        interactions.push_back({{"interaction", i.interaction}, {"tracks", i.tracks}, {"t0", i.t0}, {"t1", i.t1}});
    const nlohmann::json doc = {
        {"format", "smd-info/1"}, {"kind", "actions"}, {"tracks", tracks}, {"interactions", interactions}};
    return doc.dump(2) + "\n";
}

} // namespace smd
