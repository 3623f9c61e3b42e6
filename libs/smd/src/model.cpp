// Small lookups and names of the data model (take.hpp, library.hpp, action_list.hpp), and a track's
// sampling rate.
#include <smd/action_list.hpp>
#include <smd/error.hpp>
#include <smd/library.hpp>
#include <smd/suggest.hpp>
#include <smd/take.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace smd {

namespace {
template <class Range, class Key>
auto find_by(Range& range, const Key& key, auto member) -> decltype(&*range.begin()) {
    auto it = std::find_if(range.begin(), range.end(), [&](const auto& item) { return item.*member == key; });
    return it == range.end() ? nullptr : &*it;
}
} // namespace

const Track* Take::find(const std::string& id) const noexcept { return find_by(tracks, id, &Track::id); }
Track* Take::find(const std::string& id) noexcept { return find_by(tracks, id, &Track::id); }

const Track& select_track(const Take& take, const std::string& id, const std::string& source) {
    if (!id.empty()) {
        if (const Track* track = take.find(id)) return *track;
        std::vector<std::string> ids;
        ids.reserve(take.tracks.size());
        for (const Track& track : take.tracks) ids.push_back(track.id);
        const std::string near = did_you_mean(id, ids);
        throw Error(Location{source, {}, {}, {}}, "no track '" + id + "' (" + (near.empty() ? "" : near + " ") +
                                                      "its tracks are " + quoted_list(ids) + ")");
    }
    if (take.tracks.size() == 1) return take.tracks.front();
    if (take.tracks.empty()) throw Error(Location{source, {}, {}, {}}, "has no track");
    std::string ids;
    for (const Track& track : take.tracks)
        ids += (ids.empty() ? "'" : ", '") + track.id + "'";
    throw Error(Location{source, {}, {}, {}},
                "has " + std::to_string(take.tracks.size()) + " tracks (" + ids + "); name one with --track");
}

double track_rate_hz(const Take& take, const Track& track) {
    if (track.extra_json.empty()) return take.rate_hz;
    const nlohmann::json extras = nlohmann::json::parse(track.extra_json, nullptr, /*allow_exceptions=*/false);
    if (!extras.is_object()) return take.rate_hz;
    const auto it = extras.find("measured_rate_hz");
    if (it == extras.end() || !it->is_number()) return take.rate_hz;
    const double rate = it->get<double>();
    return std::isfinite(rate) && rate > 0.0 ? rate : take.rate_hz;
}

const ActionSpec* Library::find_action(const std::string& name) const noexcept {
    return find_by(actions, name, &ActionSpec::name);
}

const TrackActions* ActionList::find(const std::string& id) const noexcept {
    return find_by(tracks, id, &TrackActions::id);
}

const char* to_string(Zone zone) noexcept {
    switch (zone) {
    case Zone::intimate: return "intimate";
    case Zone::personal: return "personal";
    case Zone::social: return "social";
    case Zone::public_zone: return "public";
    }
    return "?";
}

const char* to_string(Constraint::Type type) noexcept {
    switch (type) {
    case Constraint::Type::distance: return "distance";
    case Constraint::Type::view: return "view";
    case Constraint::Type::mutual_view: return "mutual_view";
    case Constraint::Type::speed: return "speed";
    case Constraint::Type::state: return "state";
    }
    return "?";
}

const char* to_string(ContactSpec::Target target) noexcept {
    switch (target) {
    case ContactSpec::Target::mean: return "mean";
    case ContactSpec::Target::a: return "a";
    case ContactSpec::Target::b: return "b";
    }
    return "?";
}

const char* to_string(MatchKind kind) noexcept {
    switch (kind) {
    case MatchKind::exact: return "exact";
    case MatchKind::approximate: return "approximate";
    case MatchKind::unknown: return "unknown";
    }
    return "?";
}

std::vector<SampleRef> time_order(const Take& take) {
    std::size_t total = 0;
    for (const Track& t : take.tracks)
        total += t.samples.size();
    std::vector<SampleRef> out;
    out.reserve(total);
    std::vector<std::size_t> next(take.tracks.size(), 0);
    for (;;) {
        std::size_t best = take.tracks.size();
        for (std::size_t i = 0; i < take.tracks.size(); ++i) {
            if (next[i] >= take.tracks[i].samples.size()) continue;
            if (best == take.tracks.size() ||
                take.tracks[i].samples[next[i]].t < take.tracks[best].samples[next[best]].t)
                best = i;
        }
        if (best == take.tracks.size()) break;
        out.push_back({best, next[best]++});
    }
    return out;
}

} // namespace smd
