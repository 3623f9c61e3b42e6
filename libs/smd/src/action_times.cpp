// An action list's times from its take (action_times.hpp). The samples decide because they are what
// every consumer plays: transfer cuts the doodle at `first` / `last`, Laban classification reads those
// samples, so a stale `t0` / `t1` could only mislead the person reading the list (docs/formats.md).
#include <smd/action_times.hpp>

#include <smd/validate.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smd {

namespace {

// Half the shorter interval next to sample i: a time closer than this is that sample's, rounded.
double tolerance_at(const Track& track, std::size_t i) {
    double interval = std::numeric_limits<double>::infinity();
    if (i > 0) interval = std::min(interval, track.samples[i].t - track.samples[i - 1].t);
    if (i + 1 < track.samples.size()) interval = std::min(interval, track.samples[i + 1].t - track.samples[i].t);
    return std::isfinite(interval) ? 0.5 * interval : 1e-6;
}

// Seconds for a message, to a tenth of a millisecond: "1.4778", "1.2", "0".
std::string seconds(double t) {
    std::string text = json::number(std::round(t * 1e4) / 1e4);
    if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0) text.resize(text.size() - 2);
    return text;
}

} // namespace

AlignedActions align_action_times(const ActionList& actions, const Take& take, const std::string& source,
                                  const std::string& take_name) {
    validate_actions(actions, take, source, take_name);
    AlignedActions out{actions, {}};
    for (TrackActions& list : out.actions.tracks) {
        const Track& track = *take.find(list.id); // validate_actions checked it is there
        for (std::size_t k = 0; k < list.actions.size(); ++k) {
            ActionSegment& s = list.actions[k];
            const std::string where = (source.empty() ? "" : source + ": ") + "track '" + list.id + "', segment " +
                                      std::to_string(k + 1) + " ('" + s.action + "'): ";
            auto align = [&](double& t, std::size_t sample, const char* name, const char* which) {
                const double from_samples = track.samples[sample].t;
                if (std::abs(t - from_samples) > tolerance_at(track, sample))
                    out.warnings.push_back(where + name + " is " + seconds(t) + " s, but its " + which + " sample (" +
                                           std::to_string(sample) + ") is at " + seconds(from_samples) + " s: using " +
                                           seconds(from_samples) +
                                           " s (the samples decide; edit first / last to move a boundary)");
                t = from_samples;
            };
            align(s.t0, s.first, "t0", "first");
            align(s.t1, s.last, "t1", "last");
        }
    }
    return out;
}

} // namespace smd
