// Validation of takes (docs/decisions.md#conventions, docs/formats.md): the invariants every
// algorithm relies on — finite values, unit quaternions, strictly increasing time, unique non-empty
// track ids, a positive rate. Readers call it after parsing; the first problem found is thrown,
// located by source, track and sample index.
#include <smd/error.hpp>
#include <smd/validate.hpp>

#include <smd/internal/json.hpp>

#include <cmath>
#include <map>

namespace smd {

namespace {

bool finite(const Sample& s) {
    return std::isfinite(s.t) && std::isfinite(s.p.x) && std::isfinite(s.p.y) && std::isfinite(s.p.z) &&
           std::isfinite(s.q.w) && std::isfinite(s.q.x) && std::isfinite(s.q.y) && std::isfinite(s.q.z);
}

std::string short_number(double value) {
    std::string text = json::number(value);
    if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
    return text;
}

// A normalized double quaternion has a norm within a few ulps of 1.
constexpr double kUnitNormSlack = 1e-12;

} // namespace

void validate_take(Take& take, const std::string& source, const ValidateOptions& options) {
    auto fail = [&source](const std::string& where, const std::string& message) {
        throw Error(Location{source, {}, {}, where}, message);
    };
    if (!std::isfinite(take.rate_hz) || take.rate_hz <= 0.0)
        fail("member 'rate_hz'",
             "rate must be a positive finite number of hertz (got " + short_number(take.rate_hz) + ")");
    if (take.tracks.empty()) fail("", "take has no tracks");

    std::map<std::string, std::size_t> first_index;
    for (std::size_t i = 0; i < take.tracks.size(); ++i) {
        const std::string& id = take.tracks[i].id;
        const std::string where = "tracks[" + std::to_string(i) + "]";
        if (id.empty()) fail(where, "empty track id");
        const auto [it, inserted] = first_index.emplace(id, i);
        if (!inserted) fail(where, "duplicate track id '" + id + "' (also tracks[" + std::to_string(it->second) + "])");
    }

    for (Track& track : take.tracks) {
        const std::string name = "track '" + track.id + "'";
        if (track.samples.empty() && !options.allow_empty_tracks) fail(name, "track has no samples");
        for (std::size_t i = 0; i < track.samples.size(); ++i) {
            Sample& s = track.samples[i];
            auto where = [&] { return name + ", sample " + std::to_string(i); };
            if (!finite(s)) fail(where(), "non-finite value");
            const double norm = std::sqrt(s.q.w * s.q.w + s.q.x * s.q.x + s.q.y * s.q.y + s.q.z * s.q.z);
            if (norm == 0.0) fail(where(), "zero quaternion (not a rotation)");
            if (!(std::abs(norm - 1.0) <= options.quaternion_norm_tolerance))
                fail(where(), "quaternion norm " + short_number(norm) + " is not within " +
                                  short_number(options.quaternion_norm_tolerance) + " of 1");
            // Only renormalize what is measurably off: quaternions unit to rounding are kept bit for bit,
            // so that writing a validated take and reading it back changes nothing.
            if (std::abs(norm - 1.0) > kUnitNormSlack) s.q = s.q * (1.0 / norm);
            if (i > 0 && !(s.t > track.samples[i - 1].t))
                fail(where(), "time does not increase (" + short_number(s.t) + " after " +
                                  short_number(track.samples[i - 1].t) + " at sample " + std::to_string(i - 1) + ")");
        }
    }
}

void validate_segments(std::span<const ActionSegment> segments, const Track& track, const Location& at) {
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const ActionSegment& s = segments[k];
        Location segment = at;
        segment.where += (segment.where.empty() ? "" : ", ") + std::string("segment ") + std::to_string(k + 1) + " ('" +
                         s.action + "')";
        const std::string range = std::to_string(s.first) + "–" + std::to_string(s.last);
        if (s.first > s.last) throw Error(segment, "covers samples " + range + ", which end before they start");
        if (s.last >= track.size())
            throw Error(segment, "covers samples " + range + ", outside the track's " + std::to_string(track.size()) +
                                     " samples");
        if (k > 0 && s.first < segments[k - 1].last)
            throw Error(segment, "starts at sample " + std::to_string(s.first) +
                                     ", before the previous segment ends at " + std::to_string(segments[k - 1].last));
    }
}

void validate_actions(const ActionList& actions, const Take& take, const std::string& source,
                      const std::string& take_name) {
    for (const TrackActions& list : actions.tracks) {
        const Location at{source, {}, {}, "track '" + list.id + "'"};
        const Track* track = take.find(list.id);
        if (!track) throw Error(at, "is not a track of " + take_name);
        validate_segments(list.actions, *track, at);
    }
}

} // namespace smd
