// The Contexter, thesis §6.2.1 and §6.3: interactions across tracks, constraints and behaviour states
// on top of each track's Matcher. What it decides and why: contexter.hpp and
// docs/decisions.md#621-interaction-recognition
#include <smd/recognition/contexter.hpp>

#include <smd/error.hpp>
#include <smd/recognition/pattern.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <set>
#include <utility>

namespace smd::recognition {

namespace {

using State = std::map<std::string, bool>;

bool holds(const State& state, const State& wanted) {
    for (const auto& [name, value] : wanted) {
        const auto it = state.find(name);
        if ((it != state.end() && it->second) != value) return false;
    }
    return true;
}

void apply_sets(State& state, const State& sets) {
    for (const auto& [name, value] : sets)
        state[name] = value;
}

double zone_factor(Zone zone) {
    switch (zone) {
    case Zone::intimate: return 1.0;
    case Zone::personal: return 2.0;
    case Zone::social: return 4.0;
    case Zone::public_zone: return 8.0;
    }
    return 1.0;
}

// The event range [begin, end) of a segment (by its samples) within `events`.
std::pair<std::size_t, std::size_t> event_range(const std::vector<TokenEvent>& events, std::size_t begin,
                                                std::size_t end, const ActionSegment& s) {
    std::size_t b = begin;
    while (b < end && events[b].first < s.first)
        ++b;
    std::size_t e = b;
    while (e < end && events[e].last <= s.last)
        ++e;
    return {b, std::max(e, b)};
}

// A track's character in the scene over a time interval: mean ground position and mean facing.
struct Placement {
    glm::dvec2 p{0.0};
    glm::dvec2 forward{0.0, 1.0};
};

Placement placement_over(const Track& track, double t0, double t1, double scale) {
    Placement out;
    glm::dvec2 sum(0.0), facing(0.0);
    std::size_t count = 0;
    auto add = [&](const Sample& s) {
        sum += glm::dvec2(s.p.x, s.p.z);
        const glm::dvec3 f = s.q * glm::dvec3(0.0, 0.0, 1.0);
        const glm::dvec2 h(f.x, f.z);
        if (glm::length(h) > 1e-9) facing += glm::normalize(h);
        ++count;
    };
    for (const Sample& s : track.samples)
        if (s.t >= t0 && s.t <= t1) add(s);
    if (count == 0 && !track.samples.empty()) {
        const double mid = 0.5 * (t0 + t1);
        const auto it = std::min_element(track.samples.begin(), track.samples.end(), [&](const Sample& a, const Sample& b) {
            return std::abs(a.t - mid) < std::abs(b.t - mid);
        });
        add(*it);
    }
    if (count > 0) out.p = sum / double(count) * scale;
    if (glm::length(facing) > 1e-9) out.forward = glm::normalize(facing);
    return out;
}

// Mean ground speed (m/s in the scene) over a segment's samples.
double ground_speed(const Track& track, const ActionSegment& s, double scale) {
    if (s.last <= s.first || s.last >= track.size()) return 0.0;
    double length = 0.0;
    for (std::size_t i = s.first + 1; i <= s.last; ++i) {
        const glm::dvec3 d = track.samples[i].p - track.samples[i - 1].p;
        length += std::hypot(d.x, d.z);
    }
    const double duration = track.samples[s.last].t - track.samples[s.first].t;
    return duration > 0.0 ? length * scale / duration : 0.0;
}

// One way an interaction may have been performed: a candidate segment per role.
struct Occurrence {
    std::size_t interaction = 0;
    std::vector<std::size_t> tracks;     // per role
    std::vector<MatchedSegment> roles;   // per role, the candidate
    double t0 = 0.0, t1 = 0.0;           // common interval
    double score = 0.0;                  // Σ role durations
    double distance = 0.0;               // Σ role edits
};

bool overlaps(const ActionSegment& a, const ActionSegment& b) { return a.first <= b.last && b.first <= a.last; }

} // namespace

void ContextParams::validate() const {
    matcher.costs.validate();
    auto fail = [](const std::string& what) { throw Error("context parameters: " + what); };
    if (!(scale > 0.0) || !std::isfinite(scale)) fail("scale must be positive");
    if (!(default_radius > 0.0) || !std::isfinite(default_radius)) fail("default_radius must be positive");
    for (const auto& [id, r] : radius)
        if (!(r > 0.0) || !std::isfinite(r)) fail("radius of track '" + id + "' must be positive");
    if (!(cut_pause > 0.0) || !std::isfinite(cut_pause)) fail("cut_pause must be positive");
    if (!(min_overlap >= 0.0) || !std::isfinite(min_overlap)) fail("min_overlap must not be negative");
    if (!(max_role_distance >= 0.0) || std::isnan(max_role_distance)) fail("max_role_distance must not be negative");
}

struct Contexter::Impl {
    Library library;
    std::vector<const Track*> tracks;
    ContextParams params;

    // Matchers of the library without some actions (key: one char per action, '1' = left out).
    std::map<std::string, std::unique_ptr<Matcher>> plain;
    // Per interaction and role: a Matcher of the role's pattern (action 0) before the library's.
    std::vector<std::vector<std::unique_ptr<Matcher>>> role_matchers;
    // ... and the role's pattern alone, for its exact readings (a role performed right after another
    // gesture, whose remnants an action would have swallowed with it).
    std::vector<std::vector<Pattern>> role_patterns;

    struct TrackState {
        std::vector<TokenEvent> pending; // events not decided yet
        State state;
        std::optional<MatchedSegment> held; // an idle segment ending at a cut, merged with what follows
        std::vector<MatchedSegment> out;
    };
    std::vector<TrackState> per_track;
    std::vector<InteractionOccurrence> found;
    double last_cut = -std::numeric_limits<double>::infinity();
    double swept_to = -std::numeric_limits<double>::infinity();

    Impl(const Library& lib, std::vector<const Track*> ts, ContextParams p)
        : library(lib), tracks(std::move(ts)), params(std::move(p)) {
        params.validate();
        per_track.resize(tracks.size());
        for (std::size_t i = 0; i < tracks.size(); ++i)
            per_track[i].state = initial_state(library, *tracks[i]);
        matcher_without(std::string(library.actions.size(), '0')); // compiles (and checks) every pattern
        role_matchers.resize(library.interactions.size());
        role_patterns.resize(library.interactions.size());
        for (std::size_t x = 0; x < library.interactions.size(); ++x)
            for (const RoleSpec& role : library.interactions[x].roles) {
                Library with = library;
                ActionSpec spec;
                spec.name = role.action;
                spec.pattern = role.pattern;
                with.actions.insert(with.actions.begin(), spec);
                try {
                    role_matchers[x].push_back(std::make_unique<Matcher>(with, params.matcher, params.limits));
                    role_patterns[x].push_back(Pattern::compile(role.pattern, role.action, params.limits));
                } catch (const Error& e) {
                    throw Error("interaction '" + library.interactions[x].name + "', role '" + role.action +
                                "': " + e.what());
                }
            }
    }

    Matcher& matcher_without(const std::string& key) {
        auto& slot = plain[key];
        if (!slot) {
            Library lib = library;
            lib.actions.clear();
            for (std::size_t a = 0; a < library.actions.size(); ++a)
                if (key[a] == '0') lib.actions.push_back(library.actions[a]);
            slot = std::make_unique<Matcher>(lib, params.matcher, params.limits);
        }
        return *slot;
    }

    static std::vector<MatchedSegment> run(Matcher& m, const std::vector<TokenEvent>& events, std::size_t b,
                                           std::size_t e) {
        m.reset();
        for (std::size_t i = b; i < e; ++i)
            m.push(events[i]);
        m.finish();
        return m.take_segments();
    }

    // Whether the action of a segment may be read here: its pre-conditions and own constraints.
    bool allowed(const ActionSpec& action, const Track& track, const ActionSegment& s, const State& state) const {
        if (!holds(state, action.requires_state)) return false;
        for (const Constraint& c : action.constraints) {
            if (c.type == Constraint::Type::state && !holds(state, c.requires_state)) return false;
            if (c.type == Constraint::Type::speed) {
                const double v = ground_speed(track, s, params.scale);
                if ((c.min_speed && v < *c.min_speed) || (c.max_speed && v > *c.max_speed)) return false;
            }
        }
        return true;
    }

    // Events [b, e) of a track read by its Matcher under the behaviour rules: an action that may not
    // be read is left out and its stretch read again. `state` is updated by what is read.
    void read_range(std::size_t track, const std::vector<TokenEvent>& events, std::size_t b, std::size_t e,
                    std::string key, State& state, std::vector<MatchedSegment>& out) {
        if (b >= e) return;
        // Indices in the sub-library → library indices.
        std::vector<std::size_t> index;
        for (std::size_t a = 0; a < library.actions.size(); ++a)
            if (key[a] == '0') index.push_back(a);
        for (MatchedSegment& s : run(matcher_without(key), events, b, e)) {
            if (s.action_index) {
                const std::size_t a = index[*s.action_index];
                s.action_index = a;
                const ActionSpec& action = library.actions[a];
                if (!allowed(action, *tracks[track], s.segment, state)) {
                    const auto [sb, se] = event_range(events, b, e, s.segment);
                    std::string less = key;
                    less[a] = '1';
                    read_range(track, events, sb, se, less, state, out);
                    continue;
                }
                apply_sets(state, action.sets_state);
            }
            out.push_back(std::move(s));
        }
    }

    // The candidates of role r of interaction x on a track's events.
    std::vector<MatchedSegment> candidates(std::size_t x, std::size_t r, const std::vector<TokenEvent>& events) {
        std::vector<MatchedSegment> out;
        const std::vector<MatchedSegment> parse = run(*role_matchers[x][r], events, 0, events.size());
        for (const MatchedSegment& s : parse)
            if (s.action_index && *s.action_index == 0 && s.segment.distance <= params.max_role_distance) {
                out.push_back(s);
                out.back().action_index.reset();
            }
        for (MatchedSegment& s : exact_readings(role_patterns[x][r], events)) {
            const bool known = std::any_of(out.begin(), out.end(), [&](const MatchedSegment& c) {
                return overlaps(c.segment, s.segment) && c.segment.distance == 0.0;
            });
            // Within a longer exact reading of an action (Slap's gesture begins Stop's and Punch's):
            // a piece of that action, not the role.
            const bool piece = std::any_of(parse.begin(), parse.end(), [&](const MatchedSegment& m) {
                return m.action_index && *m.action_index != 0 && m.segment.match == MatchKind::exact &&
                       m.segment.first <= s.segment.first && s.segment.last <= m.segment.last &&
                       m.segment.last - m.segment.first > s.segment.last - s.segment.first;
            });
            if (!known && !piece) out.push_back(std::move(s));
        }
        std::sort(out.begin(), out.end(),
                  [](const MatchedSegment& a, const MatchedSegment& b) { return a.segment.first < b.segment.first; });
        return out;
    }

    // The longest exact matches of a pattern in a token stream, left to right, each starting where
    // a run of one token starts (a stroke) and not overlapping the previous one.
    std::vector<MatchedSegment> exact_readings(const Pattern& pattern, const std::vector<TokenEvent>& events) const {
        std::vector<MatchedSegment> out;
        const Dfa& dfa = pattern.dfa();
        std::size_t s = 0;
        while (s < events.size()) {
            if (s > 0 && events[s].token == events[s - 1].token) {
                ++s;
                continue;
            }
            Dfa::State state = dfa.start();
            std::optional<std::size_t> end;
            for (std::size_t e = s; e < events.size() && e < s + params.matcher.max_lookahead_tokens; ++e) {
                state = dfa.next(state, events[e].token);
                if (dfa.is_dead(state)) break;
                if (dfa.accepting(state)) end = e;
            }
            if (!end) {
                ++s;
                continue;
            }
            MatchedSegment m;
            m.segment.action = pattern.action();
            m.segment.first = events[s].first;
            m.segment.last = events[*end].last;
            m.segment.t0 = events[s].t0;
            m.segment.t1 = events[*end].t1;
            m.segment.match = MatchKind::exact;
            for (std::size_t k = s; k <= *end; ++k)
                m.tokens.push_back(events[k].token);
            out.push_back(std::move(m));
            s = *end + 1;
        }
        return out;
    }

    double radius_of(std::size_t track) const {
        for (const auto& [id, r] : params.radius)
            if (id == tracks[track]->id) return r;
        return params.default_radius;
    }

    bool constraints_hold(const Occurrence& o, const std::vector<State>* states) const {
        const InteractionSpec& spec = library.interactions[o.interaction];
        if (spec.constraints.empty()) return true;
        std::vector<std::optional<Placement>> at(o.tracks.size());
        auto place = [&](int role) -> const Placement& {
            auto& p = at[static_cast<std::size_t>(role)];
            if (!p) p = placement_over(*tracks[o.tracks[static_cast<std::size_t>(role)]], o.t0, o.t1, params.scale);
            return *p;
        };
        auto one = [&](const Constraint& c) {
            switch (c.type) {
            case Constraint::Type::distance: {
                const double d = glm::length(place(c.b).p - place(c.a).p);
                const double limit = c.zone ? zone_factor(*c.zone) * (radius_of(o.tracks[std::size_t(c.a)]) +
                                                                      radius_of(o.tracks[std::size_t(c.b)]))
                                            : c.max_distance.value_or(std::numeric_limits<double>::infinity());
                return d <= limit;
            }
            case Constraint::Type::view: {
                const glm::dvec2 to = place(c.b).p - place(c.a).p;
                if (glm::length(to) < 1e-9) return false; // one inside the other: nobody to see
                return glm::dot(glm::normalize(to), place(c.a).forward) >= c.min_dot;
            }
            case Constraint::Type::mutual_view: return glm::dot(place(c.a).forward, place(c.b).forward) <= c.max_dot;
            case Constraint::Type::state:
                return !states || holds((*states)[static_cast<std::size_t>(c.a)], c.requires_state);
            case Constraint::Type::speed: {
                const MatchedSegment& s = o.roles[static_cast<std::size_t>(c.a)];
                const double v = ground_speed(*tracks[o.tracks[std::size_t(c.a)]], s.segment, params.scale);
                return !((c.min_speed && v < *c.min_speed) || (c.max_speed && v > *c.max_speed));
            }
            }
            return true;
        };
        if (spec.any_constraint) return std::any_of(spec.constraints.begin(), spec.constraints.end(), one);
        return std::all_of(spec.constraints.begin(), spec.constraints.end(), one);
    }

    // A role read from stillness alone (Slapped: (T_STILL)+) is as long as the character stays
    // still, which may be the whole take: it is cut to the span of the roles that move, and the
    // stillness around it reads as the track reads it. False when nothing is left.
    static bool clip_still_roles(Occurrence& o, const std::vector<std::vector<TokenEvent>>& events) {
        auto still = [](const MatchedSegment& s) {
            return !s.tokens.empty() &&
                   std::all_of(s.tokens.begin(), s.tokens.end(), [](Token t) { return t == kStill; });
        };
        double m0 = std::numeric_limits<double>::infinity(), m1 = -m0;
        for (const MatchedSegment& s : o.roles)
            if (!still(s)) {
                m0 = std::min(m0, s.segment.t0);
                m1 = std::max(m1, s.segment.t1);
            }
        if (!(m1 > m0)) return true; // every role still: nothing to cut to
        o.t0 = -std::numeric_limits<double>::infinity();
        o.t1 = std::numeric_limits<double>::infinity();
        o.score = 0.0;
        for (std::size_t r = 0; r < o.roles.size(); ++r) {
            MatchedSegment& s = o.roles[r];
            if (still(s)) {
                const std::vector<TokenEvent>& ev = events[o.tracks[r]];
                std::vector<Token> kept;
                std::optional<std::size_t> first;
                std::size_t last = 0;
                for (const TokenEvent& e : ev) {
                    if (e.first < s.segment.first || e.last > s.segment.last) continue;
                    if (e.t1 <= m0 || e.t0 >= m1) continue;
                    if (!first) {
                        first = e.first;
                        s.segment.t0 = e.t0;
                    }
                    last = e.last;
                    s.segment.t1 = e.t1;
                    kept.push_back(e.token);
                }
                if (!first) return false;
                s.segment.first = *first;
                s.segment.last = last;
                s.tokens = std::move(kept);
            }
            o.t0 = std::max(o.t0, s.segment.t0);
            o.t1 = std::min(o.t1, s.segment.t1);
            o.score += s.segment.t1 - s.segment.t0;
        }
        return true;
    }

    // Every matching assignment of tracks to the roles of every interaction, on one chunk.
    std::vector<Occurrence> occurrences(const std::vector<std::vector<TokenEvent>>& events) {
        std::vector<Occurrence> out;
        const std::size_t n = tracks.size();
        // all[x][r][i]: role r of interaction x's candidates on track i.
        std::vector<std::vector<std::vector<std::vector<MatchedSegment>>>> all(library.interactions.size());
        for (std::size_t x = 0; x < library.interactions.size(); ++x) {
            const std::size_t k = library.interactions[x].roles.size();
            if (k > n) continue;
            all[x].assign(k, std::vector<std::vector<MatchedSegment>>(n));
            for (std::size_t r = 0; r < k; ++r) {
                // Roles of one pattern (the Kiss's two) have the same candidates: read them once.
                const auto same = std::find_if(library.interactions[x].roles.begin(),
                                               library.interactions[x].roles.begin() + static_cast<std::ptrdiff_t>(r),
                                               [&](const RoleSpec& other) {
                                                   return other.pattern == library.interactions[x].roles[r].pattern;
                                               });
                const auto earlier = static_cast<std::size_t>(same - library.interactions[x].roles.begin());
                for (std::size_t i = 0; i < n; ++i)
                    all[x][r][i] = earlier < r ? all[x][earlier][i] : candidates(x, r, events[i]);
            }
        }
        // A candidate inside a longer one of another role on the same track is a piece of it.
        auto inside = [](const ActionSegment& a, const ActionSegment& b) {
            return b.first <= a.first && a.last <= b.last && (b.last - b.first) > (a.last - a.first);
        };
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t x = 0; x < all.size(); ++x)
                for (std::size_t r = 0; r < all[x].size(); ++r) {
                    std::vector<MatchedSegment>& list = all[x][r][i];
                    list.erase(std::remove_if(list.begin(), list.end(),
                                              [&](const MatchedSegment& c) {
                                                  for (std::size_t y = 0; y < all.size(); ++y)
                                                      for (std::size_t q = 0; q < all[y].size(); ++q) {
                                                          if (y == x && q == r) continue;
                                                          for (const MatchedSegment& d : all[y][q][i])
                                                              if (inside(c.segment, d.segment)) return true;
                                                      }
                                                  return false;
                                              }),
                               list.end());
                }
        for (std::size_t x = 0; x < library.interactions.size(); ++x) {
            const std::size_t k = library.interactions[x].roles.size();
            if (k > n) continue;
            const std::vector<std::vector<std::vector<MatchedSegment>>>& cand = all[x];
            for (const std::vector<std::size_t>& sigma : assignments(n, k)) {
                std::vector<std::size_t> pick(k, 0);
                bool empty = false;
                for (std::size_t r = 0; r < k; ++r)
                    empty = empty || cand[r][sigma[r]].empty();
                if (empty) continue;
                // Every combination of one candidate per role (few: a role's candidates on a track
                // do not overlap each other).
                while (true) {
                    Occurrence o;
                    o.interaction = x;
                    o.tracks = sigma;
                    o.t0 = -std::numeric_limits<double>::infinity();
                    o.t1 = std::numeric_limits<double>::infinity();
                    for (std::size_t r = 0; r < k; ++r) {
                        const MatchedSegment& s = cand[r][sigma[r]][pick[r]];
                        o.roles.push_back(s);
                        o.t0 = std::max(o.t0, s.segment.t0);
                        o.t1 = std::min(o.t1, s.segment.t1);
                        o.score += s.segment.t1 - s.segment.t0;
                        o.distance += s.segment.distance;
                    }
                    if (o.t1 - o.t0 > params.min_overlap && clip_still_roles(o, events) &&
                        o.t1 - o.t0 > params.min_overlap && constraints_hold(o, nullptr))
                        out.push_back(std::move(o));
                    std::size_t r = 0;
                    while (r < k && ++pick[r] == cand[r][sigma[r]].size())
                        pick[r++] = 0;
                    if (r == k) break;
                }
            }
        }
        // Earliest first, then the longest, then library and assignment order.
        std::stable_sort(out.begin(), out.end(), [](const Occurrence& a, const Occurrence& b) {
            if (a.t0 != b.t0) return a.t0 < b.t0;
            if (a.distance != b.distance) return a.distance < b.distance;
            return a.score > b.score;
        });
        return out;
    }

    // The replay of one track's chunk: accepted role segments as they are, the stretches between
    // them read under the behaviour rules. `role_states` receives the state at each role's start.
    std::vector<MatchedSegment> replay(std::size_t track, const std::vector<TokenEvent>& events,
                                       const std::vector<std::pair<const Occurrence*, std::size_t>>& roles,
                                       State& state, std::vector<State>& role_states) {
        std::vector<MatchedSegment> out;
        std::size_t at = 0;
        const std::string all(library.actions.size(), '0');
        for (const auto& [o, r] : roles) {
            const MatchedSegment& s = o->roles[r];
            const auto [b, e] = event_range(events, 0, events.size(), s.segment);
            read_range(track, events, at, b, all, state, out);
            role_states.push_back(state);
            MatchedSegment played = s;
            played.segment.action = library.interactions[o->interaction].roles[r].action;
            out.push_back(std::move(played));
            apply_sets(state, library.interactions[o->interaction].roles[r].sets_state);
            at = e;
        }
        read_range(track, events, at, events.size(), all, state, out);
        return out;
    }

    // One chunk decided: interactions chosen, every track read.
    void decide(const std::vector<std::vector<TokenEvent>>& events) {
        std::vector<Occurrence> all = occurrences(events);
        std::vector<bool> dropped(all.size(), false);
        while (true) {
            // Greedy choice: an occurrence is taken unless one taken before uses one of its tracks
            // at overlapping samples.
            std::vector<std::size_t> taken;
            for (std::size_t c = 0; c < all.size(); ++c) {
                if (dropped[c]) continue;
                bool clash = false;
                for (const std::size_t t : taken)
                    for (std::size_t r = 0; r < all[c].tracks.size() && !clash; ++r)
                        for (std::size_t q = 0; q < all[t].tracks.size() && !clash; ++q)
                            clash = all[c].tracks[r] == all[t].tracks[q] &&
                                    overlaps(all[c].roles[r].segment, all[t].roles[q].segment);
                if (!clash) taken.push_back(c);
            }
            // Replay every track with the taken roles; check the roles' pre-conditions.
            std::vector<std::vector<std::pair<const Occurrence*, std::size_t>>> roles(tracks.size());
            for (const std::size_t t : taken)
                for (std::size_t r = 0; r < all[t].tracks.size(); ++r)
                    roles[all[t].tracks[r]].emplace_back(&all[t], r);
            for (auto& list : roles)
                std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
                    return a.first->roles[a.second].segment.first < b.first->roles[b.second].segment.first;
                });
            std::vector<State> states(tracks.size());
            std::vector<std::vector<MatchedSegment>> read(tracks.size());
            std::map<std::pair<const Occurrence*, std::size_t>, State> at_role;
            for (std::size_t i = 0; i < tracks.size(); ++i) {
                states[i] = per_track[i].state;
                std::vector<State> role_states;
                read[i] = replay(i, events[i], roles[i], states[i], role_states);
                for (std::size_t k = 0; k < roles[i].size(); ++k)
                    at_role[roles[i][k]] = role_states[k];
            }
            std::optional<std::size_t> failing;
            for (const std::size_t t : taken) {
                const Occurrence& o = all[t];
                const InteractionSpec& spec = library.interactions[o.interaction];
                std::vector<State> role_state(o.tracks.size());
                bool ok = true;
                for (std::size_t r = 0; r < o.tracks.size(); ++r) {
                    role_state[r] = at_role[{&o, r}];
                    ok = ok && holds(role_state[r], spec.roles[r].requires_state);
                }
                if (!ok || !constraints_hold(o, &role_state)) {
                    failing = t;
                    break;
                }
            }
            if (failing) {
                dropped[*failing] = true; // and choose again without it
                continue;
            }
            for (std::size_t i = 0; i < tracks.size(); ++i) {
                per_track[i].state = states[i];
                emit(i, std::move(read[i]));
            }
            for (const std::size_t t : taken) {
                const Occurrence& o = all[t];
                InteractionOccurrence occ;
                occ.interaction = library.interactions[o.interaction].name;
                occ.t0 = std::numeric_limits<double>::infinity();
                occ.t1 = -std::numeric_limits<double>::infinity();
                for (std::size_t r = 0; r < o.tracks.size(); ++r) {
                    occ.tracks.push_back(tracks[o.tracks[r]]->id);
                    occ.t0 = std::min(occ.t0, o.roles[r].segment.t0);
                    occ.t1 = std::max(occ.t1, o.roles[r].segment.t1);
                }
                found.push_back(std::move(occ));
            }
            return;
        }
    }

    // Segments of a chunk appended to a track's output; an idle segment at a cut is held and merged
    // with the idle segment the next chunk starts with (the cut falls in a pause).
    void emit(std::size_t track, std::vector<MatchedSegment> segments) {
        TrackState& ts = per_track[track];
        for (MatchedSegment& s : segments) {
            if (ts.held) {
                if (ts.held->segment.action == s.segment.action && s.segment.action == params.matcher.idle_action &&
                    ts.held->segment.match == s.segment.match) {
                    MatchedSegment& h = *ts.held;
                    h.segment.last = s.segment.last;
                    h.segment.t1 = s.segment.t1;
                    h.segment.distance += s.segment.distance;
                    h.tokens.insert(h.tokens.end(), s.tokens.begin(), s.tokens.end());
                    continue;
                }
                ts.out.push_back(std::move(*ts.held));
                ts.held.reset();
            }
            ts.out.push_back(std::move(s));
        }
        if (!ts.out.empty() && ts.out.back().segment.action == params.matcher.idle_action) {
            ts.held = std::move(ts.out.back());
            ts.out.pop_back();
        }
    }

    static std::vector<std::vector<std::size_t>> assignments(std::size_t n, std::size_t k) {
        std::vector<std::vector<std::size_t>> out;
        std::vector<std::size_t> current;
        std::vector<bool> used(n, false);
        auto rec = [&](auto&& self) -> void {
            if (current.size() == k) {
                out.push_back(current);
                return;
            }
            for (std::size_t i = 0; i < n; ++i) {
                if (used[i]) continue;
                used[i] = true;
                current.push_back(i);
                self(self);
                current.pop_back();
                used[i] = false;
            }
        };
        rec(rec);
        return out;
    }

    // The first moment after the last cut when every track has been still for cut_pause seconds,
    // found on the events pushed so far (it depends only on the data, not on the order of pushes).
    std::optional<double> next_cut() const {
        double horizon = std::numeric_limits<double>::infinity();
        for (const TrackState& ts : per_track) {
            if (ts.pending.empty()) return std::nullopt;
            horizon = std::min(horizon, ts.pending.back().t1);
        }
        // Each track's still runs (consecutive T_STILL events) after the last cut, up to the horizon.
        std::vector<std::vector<std::pair<double, double>>> runs(per_track.size());
        for (std::size_t i = 0; i < per_track.size(); ++i) {
            const std::vector<TokenEvent>& ev = per_track[i].pending;
            for (std::size_t k = 0; k < ev.size(); ++k) {
                if (ev[k].token != kStill) continue;
                const double a = ev[k].t0;
                while (k + 1 < ev.size() && ev[k + 1].token == kStill)
                    ++k;
                runs[i].emplace_back(a, std::min(ev[k].t1, horizon));
            }
        }
        // Sweep the intersection of all tracks' runs.
        std::vector<std::pair<double, double>> common = runs[0];
        for (std::size_t i = 1; i < runs.size(); ++i) {
            std::vector<std::pair<double, double>> next;
            std::size_t a = 0, b = 0;
            while (a < common.size() && b < runs[i].size()) {
                const double lo = std::max(common[a].first, runs[i][b].first);
                const double hi = std::min(common[a].second, runs[i][b].second);
                if (hi > lo) next.emplace_back(lo, hi);
                (common[a].second < runs[i][b].second ? a : b)++;
            }
            common = std::move(next);
        }
        for (const auto& [lo, hi] : common)
            if (lo > last_cut && hi - lo >= params.cut_pause) return lo + 0.5 * params.cut_pause;
        return std::nullopt;
    }

    void cut(double at) {
        std::vector<std::vector<TokenEvent>> chunk(per_track.size());
        for (std::size_t i = 0; i < per_track.size(); ++i) {
            std::vector<TokenEvent>& ev = per_track[i].pending;
            std::size_t k = 0;
            while (k < ev.size() && 0.5 * (ev[k].t0 + ev[k].t1) < at)
                ++k;
            chunk[i].assign(ev.begin(), ev.begin() + static_cast<std::ptrdiff_t>(k));
            ev.erase(ev.begin(), ev.begin() + static_cast<std::ptrdiff_t>(k));
        }
        decide(chunk);
        last_cut = at;
    }

    void push(std::size_t track, const TokenEvent& event) {
        if (track >= per_track.size()) throw Error("Contexter: track index out of range");
        per_track[track].pending.push_back(event);
        // Look for a cut only when every track has moved on by a tenth of a second.
        double horizon = std::numeric_limits<double>::infinity();
        for (const TrackState& ts : per_track)
            horizon = ts.pending.empty() ? -std::numeric_limits<double>::infinity() : std::min(horizon, ts.pending.back().t1);
        if (horizon < swept_to + 0.1) return;
        swept_to = horizon;
        while (const std::optional<double> at = next_cut())
            cut(*at);
    }

    void finish() {
        while (const std::optional<double> at = next_cut())
            cut(*at);
        std::vector<std::vector<TokenEvent>> chunk(per_track.size());
        for (std::size_t i = 0; i < per_track.size(); ++i)
            chunk[i] = std::move(per_track[i].pending);
        for (TrackState& ts : per_track)
            ts.pending.clear();
        decide(chunk);
        for (TrackState& ts : per_track)
            if (ts.held) {
                ts.out.push_back(std::move(*ts.held));
                ts.held.reset();
            }
    }
};

Contexter::Contexter(const Library& library, std::vector<const Track*> tracks, ContextParams params)
    : m_impl(std::make_unique<Impl>(library, std::move(tracks), std::move(params))) {}
Contexter::~Contexter() = default;
Contexter::Contexter(Contexter&&) noexcept = default;
Contexter& Contexter::operator=(Contexter&&) noexcept = default;

void Contexter::push(std::size_t track, const TokenEvent& event) { m_impl->push(track, event); }
void Contexter::finish() { m_impl->finish(); }

ContextOutput Contexter::take() {
    ContextOutput out;
    for (Impl::TrackState& ts : m_impl->per_track) {
        out.tracks.push_back(std::move(ts.out));
        ts.out.clear();
    }
    out.interactions = std::move(m_impl->found);
    m_impl->found.clear();
    return out;
}

ContextOutput recognize_scene(const Library& library, const std::vector<const Track*>& tracks,
                              const std::vector<std::vector<TokenEvent>>& events, const ContextParams& params) {
    Contexter contexter(library, tracks, params);
    for (std::size_t i = 0; i < events.size(); ++i)
        for (const TokenEvent& e : events[i])
            contexter.push(i, e);
    contexter.finish();
    return contexter.take();
}

} // namespace smd::recognition
