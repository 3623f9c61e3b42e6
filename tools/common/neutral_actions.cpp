#include "neutral_actions.hpp"

#include <smd/error.hpp>
#include <smd/recognition/synth.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <utility>

namespace smd::tools {

std::function<std::optional<Track>(const ActionSegment&, const Track&)> neutral_performer(const Library& library) {
    // One synthesis per action, duration (in samples) and rate.
    auto cache = std::make_shared<std::map<std::pair<std::string, std::pair<long, long>>, std::optional<Track>>>();
    return [&library, cache](const ActionSegment& segment, const Track& track) -> std::optional<Track> {
        if (!library.find_action(segment.action) || segment.last <= segment.first || segment.last >= track.size())
            return std::nullopt;
        const double t0 = track.samples[segment.first].t, t1 = track.samples[segment.last].t;
        if (!(t1 > t0)) return std::nullopt;
        const double rate = double(segment.last - segment.first) / (t1 - t0);
        const auto key = std::pair{segment.action, std::pair{long(segment.last - segment.first), std::lround(rate * 1000.0)}};
        if (const auto it = cache->find(key); it != cache->end()) return it->second;
        recognition::Script script;
        script.rate_hz = rate;
        recognition::ScriptTrack st;
        st.id = "neutral";
        recognition::ScriptAction a;
        a.action = segment.action;
        a.duration = t1 - t0;
        st.actions.push_back(a);
        script.tracks.push_back(std::move(st));
        std::optional<Track> out;
        try {
            Take take = recognition::synthesize_script(script, library, recognition::SynthParams{});
            if (!take.tracks.empty() && take.tracks.front().size() >= 2) out = std::move(take.tracks.front());
        } catch (const Error&) {
            out = std::nullopt; // the pattern cannot fill the duration: read the segment as it is
        }
        return (*cache)[key] = out;
    };
}

} // namespace smd::tools
