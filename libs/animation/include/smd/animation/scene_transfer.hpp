#pragma once
// The main job as one call (thesis ch. 5): a take and its action list become a scene in which every
// track with actions is a character playing them along the doodle's ground-projected path, ready for
// write_glb. `smd-transfer` parses its options, loads the inputs and calls transfer_scene.

#include <smd/action_list.hpp>
#include <smd/animation/action_clips.hpp>
#include <smd/animation/gltf.hpp>
#include <smd/animation/ground.hpp>
#include <smd/animation/interaction_contacts.hpp>
#include <smd/animation/sequence_transfer.hpp>
#include <smd/library.hpp>
#include <smd/take.hpp>

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace smd::animation {

// How an interaction of the action list is played (thesis §6.2.2).
enum class InteractionMethod {
    synchronized, // each role's clip as it is, where its character stands
    contacts      // method 2: the clips adapted so that the interaction's contacts hold
};

struct SceneParams {
    SequenceParams sequence; // its fps is not read: a scene plays at the rate its clips were loaded at
    // The library's interactions (their roles and contacts), to play the list's interactions by.
    std::vector<InteractionSpec> interactions;
    InteractionMethod interaction_method = InteractionMethod::contacts;
    InteractionContactParams contact;
    // The list's interactions placed by method 1 before the transfer (smd/story/placement.hpp), by
    // name and t0: recorded with method "placement" (their contacts are still held as above).
    std::vector<std::pair<std::string, double>> placed;
    std::string take_name;      // the take as the user named it: in the scene's extras and in errors
    std::string actions_source; // the action list's file (or what it came from), in errors
    bool debug_curves = false;  // also each track's doodle and transferred root path as line strips
    // Called after each track is transferred, with its id (progress output); may be empty.
    std::function<void(const std::string& track)> on_track;
};

// The characters of a scene: which clip set (character and its clips) plays each track. All of them
// must have been loaded at one rate (ActionClipSet::fps): the scene plays at it.
struct SceneCast {
    const ActionClipSet* fallback = nullptr;              // tracks not in by_track
    std::map<std::string, const ActionClipSet*> by_track; // track id → its character's clips
};

struct Scene {
    GltfOutput gltf; // characters in take order, the `scene` animation, the ground's surface
    std::vector<std::string> warnings;
};

// The segment of a track's `segments` that plays a role performing `action` in an interaction
// occurrence over [t0, t1] (take seconds): the one of that action overlapping it most, not more than
// 1 s apart; none when there is none. How transfer_scene (and the placement) find a role's part.
std::optional<std::size_t> role_segment(std::span<const ActionSegment> segments, const std::string& action, double t0,
                                        double t1);

// The radius (m, in the scene) of the sphere about the character's rest-pose bounding box centre
// that holds every joint: r_i of Hall's zones (thesis §6.3.1) for the Contexter's constraints.
double rest_bounding_radius(const ActionClipSet& clips);

// The ground a take is transferred onto: `file`'s ground, or the plane y = 0 (with a warning) when
// the doodle overhangs it nowhere; a warning counts the samples outside it, which keep the last
// height. `ground_name` names the file in the warnings, which `warnings` receives.
Ground ground_for_take(GroundFile file, const Take& take, const std::string& ground_name,
                       std::vector<std::string>& warnings);

// Checks the list against the take (validate_actions) and the library (every action has a clip;
// "unknown" segments play Idle, with a warning), then transfers each track with actions
// (transfer_sequence) to its character (the cast's), whose node and animation are named after the
// track id (made unique). Tracks without actions are not animated, with a warning. The scene's extras
// name the take and list every segment with its character (segment_extras.hpp). Throws Error naming
// the file and the segment for a list that does not fit, and when no track has actions.
//
// One clock, one space (thesis §6.1: the tracks are synchronized and share one space): every
// character's animation covers the whole take, from its earliest to its latest sample over all
// tracks, at take times; before its own first sample a character holds its first pose, after its
// last sample its last one. Positions are the doodle's own (the trajectory transfer's in-place offset
// is taken back by the next travelling segment, TrajectoryParams::absorb_offset), so characters stand
// where their props were relative to each other.
//
// Interactions (§6.2.2): each of the list's interactions between animated characters is recorded in
// the scene's extras; with InteractionMethod::contacts, each contact of its spec (found by name in
// params.interactions) is held by apply_contact at the time its stage gives in role a's clip as
// played, editing the two role segments (a warning when a joint is missing or out of reach), and
// recorded with the written node names.
Scene transfer_scene(const Take& take, const ActionList& actions, const SceneCast& cast, const Ground& ground,
                     const SceneParams& params);
// Every track played by the one character of `clips`.
Scene transfer_scene(const Take& take, const ActionList& actions, const ActionClipSet& clips, const Ground& ground,
                     const SceneParams& params);

} // namespace smd::animation
