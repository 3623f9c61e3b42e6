#pragma once
// The Contexter (thesis §6.2.1, Fig. 6.6): every track's token stream read in parallel, interactions
// between tracks found, and the behaviour rules of §6.3 applied to what the Matchers read.
//
//  - Interactions. For an interaction of k roles among the take's n tracks, every assignment of
//    tracks to roles (k!·C(n,k) of them, n, k ≤ 4 in practice) is tried. A role's candidates on a
//    track are the segments a global parse of that track reads as the role's pattern when the pattern
//    competes with the library's actions (and wins ties): the role is read with the same tolerance
//    as an action, and a gesture an action explains better is not the role; and the exact readings
//    of the role's pattern alone (a role performed straight after another gesture, whose remnants an
//    action would swallow with it), unless an action reads a longer stretch around it exactly (Slap's
//    gesture begins Stop's: a Stop is not a Slap). An assignment matches
//    when each role has a candidate on its track, the candidates' time intervals share a common
//    interval (synchronicity, §6.2.2), and the interaction's constraints hold over that interval;
//    among overlapping matches the earliest, then the closest (Σ edits), then the longest (Σ role
//    durations) wins, each role's candidate being the longest match of its pattern there (§6.2.1).
//    A candidate that lies within a longer candidate of another role on the same track is not one
//    (a Kiss gesture holds two Slap gestures; it is not two slaps). A role read only from stillness
//    (Slapped: (T_STILL)+) is cut to the span of the roles that move. A track's segments over a
//    matched role become the role's action; elsewhere the track reads as the Matcher alone reads it
//    (the "held" actions are released: an interaction that fails changes nothing). So interactions
//    have priority over single actions.
//  - Constraints (§6.3), in the scene the take is transferred to (positions on the ground, scaled by
//    `scale` like smd-transfer's, which is 1): each track's character stands at its prop's mean
//    horizontal position over the common interval and faces its prop's mean horizontal forward (+Z);
//    distance D(a, b, zone) ≤ zone factor (1, 2, 4, 8) × (r_a + r_b) with the characters'
//    bounding-sphere radii, or ≤ metres; view V(from, to, γ): dot(unit(P_to − P_from), F_from) ≥ γ;
//    mutual view MV(a, b, β): dot(F_a, F_b) ≤ β; state: the role's character holds the variables.
//    An action's own constraints (speed, state) are checked on its own segment.
//  - Behaviour states (§6.3.3). Every track's character starts with the library's initial_state,
//    overridden by the track's "state" object; an action or role whose `requires` do not hold is not
//    read (the stretch is read again without it); `sets` apply at the end of the segment
//    (initial_state: states.hpp).
//
// Streaming: push() each track's token events as the Segmenters emit them; the Contexter decides
// everything before a moment when every track has been still for `cut_pause` seconds (no role of
// an interaction needs every character still, so nothing is cut that could have matched), and the
// rest at finish(). Batch (recognize_scene) is the streaming class fed everything, so both agree.
// Decisions: docs/decisions.md#621-interaction-recognition

#include <smd/action_list.hpp>
#include <smd/library.hpp>
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/states.hpp>
#include <smd/recognition/token.hpp>
#include <smd/take.hpp>

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace smd::recognition {

struct ContextParams {
    MatcherParams matcher;
    PatternLimits limits;
    double scale = 1.0;                          // doodle metres → scene metres
    double default_radius = kDefaultCharacterRadius; // smd/library.hpp: the mannequin's
    // By track id: the character's bounding-sphere radius, m (tracks not listed: default_radius).
    std::vector<std::pair<std::string, double>> radius;
    double cut_pause = 1.0;                      // s of common stillness that lets the Contexter decide
    double min_overlap = 0.0;                    // s: the role intervals' intersection must be longer
    // Edits (the global parse's costs, matcher.hpp) a role's reading may have: a role is read with
    // the tolerance of an action, up to less than one 90° substitution.
    double max_role_distance = 0.9;

    // Throws smd::Error naming the first bad field.
    void validate() const;
};

// What the Contexter decided, per track and for the scene.
struct ContextOutput {
    std::vector<std::vector<MatchedSegment>> tracks; // per track, in order; role segments have no action_index
    std::vector<InteractionOccurrence> interactions; // tracks in role order; t0, t1: the role segments' span
};

class Contexter {
public:
    // `tracks` gives each track's samples (positions and headings for the constraints) and id; they
    // must outlive the Contexter. Compiles every pattern once; a bad one throws its located Error.
    Contexter(const Library& library, std::vector<const Track*> tracks, ContextParams params = {});
    ~Contexter();
    Contexter(Contexter&&) noexcept;
    Contexter& operator=(Contexter&&) noexcept;
    Contexter(const Contexter&) = delete;
    Contexter& operator=(const Contexter&) = delete;

    // The next token event of track `track` (index into the constructor's tracks).
    void push(std::size_t track, const TokenEvent& event);
    // End of the take: decides the rest.
    void finish();
    // What was decided since the last call (segments appended per track, interactions found).
    ContextOutput take();

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

// Batch form: every track's events pushed, then finished.
ContextOutput recognize_scene(const Library& library, const std::vector<const Track*>& tracks,
                              const std::vector<std::vector<TokenEvent>>& events, const ContextParams& params = {});

} // namespace smd::recognition
