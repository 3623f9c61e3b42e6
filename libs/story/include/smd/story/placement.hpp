#pragma once
// Interaction placement (thesis §6.2.2, method 1, eq. 6.1–6.3), where recognition meets animation:
// before an interaction plays, role 0's character (the reference) stays where it is and every other
// role's character walks to where the interaction's multi-character animation has it at its first
// frame (the library's `placement`: an offset and a relative facing in role 0's frame), with an
// implicit Walk synthesized from the Walk pattern (§6.4, smd/recognition/synth.hpp); the reference
// waits in Idle. After the interaction the movers walk back along the reversed path. The walks take
// δt (the longest mover's); every later action of every track starts t_off = 2δt later (the thesis's
// preferred choice: tracks outside the interaction wait in Idle once they end what they were doing
// when it began), or, with PlacementTime::shorten, the walks take the first and last δt of the
// interaction itself and nothing moves in time.
//
// It works on smd data: the take gains the walks' and waits' samples (and later samples move by
// t_off), the action list their segments (and later segments and interactions their indices and
// times); transfer_scene then plays the result like any other list. Where the characters stand and
// face is read off the trajectory transfer's plan of each track (animation's plan_sequence), so the
// placement is the characters' own, not the props'.
//
// Decisions where §6.2.2 is silent (docs/decisions.md#622-interaction-transfer):
//  - the walk's last stretch (`run_in`) is straight along the goal facing, because characters face
//    along their path: a mover whose place lies straight ahead (or straight behind, with Walk Back)
//    walks one straight leg; any other goes round through a point `run_in` behind its place;
//  - the return is the outward path reversed and played by the opposite walk (Walk ↔ Walk Back),
//    so the mover steps back facing its partner. The printed π turn (`turn_back`) makes the return a
//    forward walk but spins the character half a turn within the transition when the interaction
//    ends; it is kept as an option;
//  - the return ends where the role's own doodle ends, and the role's samples are moved rigidly
//    (turned about +Y and translated) to the place, so the doodle stays continuous.

#include <smd/action_list.hpp>
#include <smd/animation/scene_transfer.hpp>
#include <smd/library.hpp>
#include <smd/recognition/synth.hpp>
#include <smd/take.hpp>

#include <string>
#include <vector>

namespace smd::story {

enum class PlacementTime {
    wait,   // the walks are inserted: t_off = 2δt, tracks outside the interaction wait in Idle
    shorten // the walks replace the first and last δt of the interaction: t_off = 0
};

struct PlacementParams {
    PlacementTime time = PlacementTime::wait;
    // Place every interaction that has a placement; false: only those whose library method is
    // "placement".
    bool all = false;
    double walk_speed = 0.8;    // m/s: a walk lasts its path length / walk_speed, at least what its pattern needs
    double run_in = 0.4;        // m: the straight last stretch along the goal facing
    double min_distance = 0.02; // m: a mover this close to its place and facing within min_turn does not walk
    double min_turn = 0.035;    // rad (2°)
    bool turn_back = false;     // §6.2.2 as printed: the return turned by π (see above)
    std::string walk = "Walk";
    std::string walk_back = "Walk Back"; // the opposite walk; "" or not in the library: the return is turned
    std::string idle = "Idle";
    recognition::SynthParams synth; // rate_hz: the take's; seed, speed: of the implicit walks
};

struct PlacedRole {
    std::string track;
    double distance = 0.0;       // D_k (eq. 6.1), m: 0 for the reference
    double walk_seconds = 0.0;   // its walk's duration, 0 when it does not walk
    std::string walk_action;     // the walk it plays there ("" for none)
    std::size_t walk_first = 0;  // the walk's samples in the placed take (valid when walk_seconds > 0)
    std::size_t walk_last = 0;
};

struct PlacedInteraction {
    std::string interaction;
    std::size_t index = 0;           // in the action list's interactions
    double t0 = 0.0, t1 = 0.0;       // the occurrence's times in the placed list
    std::vector<std::string> tracks; // in role order
    double walks_start = 0.0;        // take seconds (placed take): the walks begin
    double delta = 0.0;              // δt, s: the longest walk
    double t_off = 0.0;              // s: what every later action was delayed by
    std::vector<PlacedRole> roles;   // in role order
};

struct Placement {
    Take take;
    ActionList actions;
    std::vector<PlacedInteraction> placed;
    std::vector<std::string> warnings;
};

// Places the list's interactions (in time order) that have a placement in `library` and are chosen
// by params.all / their method. `cast`, `ground` and `scene` are what transfer_scene will be called
// with: they say where each character stands. An interaction that cannot be placed (a track missing,
// a role segment not found or starting at its track's first sample, overlapping an interaction
// placed before) is left as it is, with a warning. Throws smd::Error for a list that does not fit the
// take, or a library without the walk and idle actions.
Placement place_interactions(const Take& take, const ActionList& actions, const Library& library,
                             const animation::SceneCast& cast, const animation::Ground& ground,
                             const animation::SceneParams& scene, const PlacementParams& params = {});

} // namespace smd::story
