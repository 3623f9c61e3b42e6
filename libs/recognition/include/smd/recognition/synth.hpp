#pragma once
// Doodle synthesis (thesis §6.4, "Implicit Actions"): the inverse of recognition. An action's pattern
// gives a minimal word (its Levenshtein expression, §4.2.3), every token of it becomes a straight
// stroke in the prop's current local frame, and the strokes are sized so that the Segmenter (§4.2.2)
// emits exactly the planned tokens. Targets are reached by rotating, then scaling about the first point
// (eq. 6.8), with the rotation spread over the translation samples (eq. 6.9) so the prop turns
// gradually instead of jumping. `human` adds what a hand does, bounded so the tokens do not change.
//
// Sample budget (α = max(1, round(alpha_seconds · rate)), docs/decisions.md#422-tokenization): the
// Segmenter emits floor(L / (α + 1)) tokens from a run of L samples of one class and drops the rest.
// So a run that must emit k tokens gets between k(α+1) and k(α+1)+α samples. An action of duration t gets
// N = round(t · rate) samples; when N exceeds what one pass of the word can fill, the word is stretched:
// cyclic actions repeat the whole word (as the pattern allows), other tokens are repeated one at a
// time, round-robin, where the pattern's DFA still accepts the result (the thesis's m = t·F_d/(n·α)
// segments per token). Durations outside what the pattern allows throw smd::Error saying the bounds.
//
// Script format (JSON, "format": "smd-script/1"):
//   { "format": "smd-script/1", "rate_hz": 90, "library": "optional/path.library.json",
//     "tracks": [ { "id": "hero", "character": "knight",
//                   "start": { "p": [x, y, z], "yaw": radians, "t": seconds },
//                   "actions": [ { "action": "Walk", "duration": 2.0, "target": [x, y, z], "repeat": 3,
//                                  "effort": { "time": 1, "weight": -0.5 } },
//                                { "interaction": "Kiss", "role": 0, "duration": 0.6 },
//                                { "action": "Idle", "duration": 0.5 } ] },
//                 { "id": "witch", "start": { "p": [x, y, z], "face": "hero" }, "actions": [ ... ] } ] }
// Consecutive actions follow each other directly: nothing is inserted unless the script says Idle.
//  - start.t (default 0, at most kMaxTrackSeconds): the time of the track's first sample; its samples
//    are t + i / rate_hz, so tracks of one take may start at different times (an Idle at the start
//    of a track delays it too, but the prop is then on stage, still).
//  - start.face: the id of another track; the yaw that turns the prop's forward (+Z) horizontally
//    towards that track's start position (yaw = atan2(dx, dz)). Not with "yaw"; an unknown id, the
//    track itself, or a track starting at the same horizontal place is an error.
//  - "interaction" + "role" instead of "action": the action performs that role of a library
//    interaction (thesis §6.2.1): its samples are synthesized from the role's pattern exactly as an
//    action's (minimal word stretched to the duration; roles are never cyclic) and the action
//    performed is the role's "action". Which tracks perform an interaction together is not written:
//    give its roles to the tracks at overlapping times (an Idle before one pads it).
//
// Effort (optional, each of "space", "time", "weight", "flow" a number in [-1, 1], absent = neutral;
// signs: docs/decisions.md#conventions) renders the action with smd/effort_profile.hpp's law, within
// what keeps the Segmenter's tokens — and so the recognized actions — exactly those of the plain doodle
// (the stroke sample counts and directions are fixed by the plan; only speeds along a stroke change,
// never below kEffortMinSpeed of the nominal speed, far above the still threshold):
//  - Time: speeds along a stroke follow the Time warp, raised by a floor so no sample nears
//    stillness. Sustained: one smooth symmetric bell over the stroke (floor 0.6 of the mean speed:
//    gentle, slower at the corners); neutral: minimum jerk over the stroke (floor 0.4); Sudden: a
//    front-loaded impulse in every token's window of α + 1 samples (floor 0.35), so that a sudden
//    hand moves in quick beats however long the stroke; values in between blend. The duration stays
//    the script's: the duration factor is not applied.
//  - Weight: the square root of the amplitude scale (× 0.84 Light … × 1.16 Strong) on every stroke's
//    speed, and for Strong bursts of half the law's depth (speed × 1 ± 0.3) across the action, one
//    burst per ~0.5 s. Its uniformity (§4.3) shapes each stroke's bell before Sudden's beats: Light
//    evens it about its mean (70 % of its variation gone), Strong sharpens it (speed / mean raised to
//    the power 1.5, renormalized), the stroke's length kept. With a target the end still lands on it
//    (the target fixes the translation's size, so amplitude is lost there but uniformity is not).
//  - Space and Flow: not rendered (docs/decisions.md#443-classifiers-comparison-and-discussion); the
//    label is carried to the action list only.
// An action without "effort" is synthesized exactly as before (same samples).

#include <smd/action_list.hpp>
#include <smd/effort.hpp>
#include <smd/error.hpp>
#include <smd/library.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/token.hpp>
#include <smd/take.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace smd::recognition {

// What --human adds, and the Segmenter thresholds it keeps clear of (defaults: segmenter.hpp).
struct HumanParams {
    double speed_floor = 0.4;          // slowest sample of a stroke / its fastest (raised min-jerk bell)
    double speed_jitter = 0.15;        // each stroke's speed × uniform [1 − j, 1 + j]
    double tremor_amplitude = 0.0005;  // m, per axis, band 6–11 Hz (physiological tremor)
    double tremor_angular_amplitude = 0.002; // rad, per axis
    double tremor_min_hz = 6.0;
    double tremor_max_hz = 11.0;
    double pause_probability = 0.25;   // a corner between strokes holds still instead of blending
    bool blend_corners = true;         // corners of up to floor(α/2) samples between strokes
    double rho = kDefaultRho;
    double still_floor_speed = kDefaultStillFloorSpeed;
    double still_floor_angular = kDefaultStillFloorAngular;
    double axis_cos = kDefaultAxisCos;
};

struct SynthParams {
    double rate_hz = 90.0;
    // Per-sample displacement D = speed / rate_hz (m) and angular step angular_speed / rate_hz (rad):
    // the thesis's "2ε", kept physical so that a doodle lasts the same at any rate
    // (docs/decisions.md#conventions).
    double speed = 0.5;          // m/s
    double angular_speed = 2.0;  // rad/s
    double alpha_seconds = kDefaultAlphaSeconds;  // must equal the Segmenter's
    std::uint64_t seed = 1;
    bool human = false;
    HumanParams human_params;
    // eq. 6.9: spread a target's rotation over the translation samples. Off: the rotation is rigid and
    // the action's first sample carries the whole turn (it then reads as a rotation sample).
    bool smooth_orientation = true;

    // Throws smd::Error naming the first bad field.
    void validate() const;
};

// A prop pose: position (m, world) and prop → world rotation.
struct Pose {
    glm::dvec3 p{0.0};
    glm::dquat q{1.0, 0.0, 0.0, 0.0};
};
// Upright at `p`, facing `yaw` radians about world +Y (yaw 0 faces world +Z).
Pose pose_from_yaw(const glm::dvec3& p, double yaw);

// The minimal word of a pattern: Dfa::shortest_word(), i.e. the Levenshtein expression of §4.2.3 with
// `+` taken once, `*` and `?` dropped and, among alternatives, the shortest (then smallest by token id)
// chosen. Always a word the pattern accepts. Throws smd::Error for an empty language.
std::vector<Token> levenshtein_word(const Pattern& pattern);

// One action to synthesize.
struct ActionRequest {
    double duration = 1.0;                  // s; N = round(duration · rate) samples
    std::optional<glm::dvec3> target;       // end position (eq. 6.8)
    std::optional<std::size_t> repeat;      // passes of the word (cyclic actions); default: chosen
    bool cyclic = false;                    // may repeat the whole word to fill the duration
    std::string name;                       // for error messages
    Effort effort{};                        // neutral: the plain doodle (see the script format above)
};

// Slowest translation or rotation sample of an Effort-rendered stroke, × the nominal speed (before
// --human's per-stroke speed jitter).
inline constexpr double kEffortMinSpeed = 0.4;

// A run of one class: `emissions` tokens from `samples` samples (+ `corner` transition samples after it).
struct Stroke {
    Token token = kStill;
    std::size_t emissions = 1;
    std::size_t samples = 0;
    std::size_t corner = 0;
};

// The planned emissions and strokes of one action (what the Segmenter must emit, in order).
struct ActionPlan {
    std::vector<Token> emissions;
    std::vector<Stroke> strokes;
    std::size_t samples = 0;  // Σ stroke samples + corners = round(duration · rate)
};

// Emissions for `request` from the pattern's minimal word, stretched as above; throws smd::Error when
// the duration is too short or longer than the pattern can fill (message gives the range in seconds).
ActionPlan plan_action(const Pattern& pattern, const ActionRequest& request, const SynthParams& params);

// Synthesizes one action as a track starting at `start` (sample 0 = start pose at t = 0, then each
// sample displaced by its stroke). With a target the end lands on it (to ~1e-9 m).
Track synthesize_action(const Pattern& pattern, const ActionRequest& request, const SynthParams& params,
                        const Pose& start = {});
// A plain token word, each token emitted once (equal neighbours emit one each): no stretching, so the
// duration must lie in the word's range. Throws smd::Error otherwise.
Track synthesize_word(std::span<const Token> word, double duration_s, const SynthParams& params,
                      const Pose& start = {});

// --- scripts -----------------------------------------------------------------------------------
struct ScriptAction {
    std::string action;  // an action of the library; "" when the action performs a role
    double duration = 0.0;
    std::optional<glm::dvec3> target;
    std::optional<std::size_t> repeat;
    Effort effort{};  // absent members stay absent
    std::string interaction{};  // "" for an action; else the library interaction whose role it performs
    std::size_t role = 0;       // that role's index in the interaction
    // Where the script names the action or interaction, and gives the role: synthesize_script's
    // errors against the library (unknown name, role out of range) point there (file, line, column).
    Location at{};
    Location role_at{};
};
struct ScriptTrack {
    std::string id;
    std::string character;
    Pose start;
    double start_time = 0.0;  // s: the time of the first sample ("start": {"t"})
    std::vector<ScriptAction> actions;
};
struct Script {
    double rate_hz = 90.0;
    std::string library;  // optional path as written (relative to the script's folder), "" = default
    std::vector<ScriptTrack> tracks;
};

// What a script may ask for. parse_script refuses more with an error at the value (file, line,
// column); make_plan / synthesize_action refuse requests beyond kMaxRepeat and kMaxScriptSamples too.
// The limits are on what the text can multiply, not on its size: a repeat count allocates the word
// repeated before anything is checked against the duration, and a duration × rate is the number of
// samples written (64 bytes each in memory, ~100 in the take file), while planning a stretched
// action costs about the square of its token count (some 15 tokens a second at any rate).
//  - repeat: at most 1000 passes of an action's word (a cyclic action drawn for minutes at a
//    normal step rate needs a few hundred).
//  - rate_hz: at most 10 kHz (tracking devices deliver at most 1 kHz).
//  - a track: at most 10 minutes of actions in total (a story performed with props lasts minutes;
//    the thesis's takes are under a minute), which plans in about a second per track.
//  - the whole script: at most 2^22 samples over all tracks (256 MiB of samples, ~400 MB of take
//    text: 10 minutes of 7 tracks at 1 kHz, or 77 tracks at 90 Hz).
inline constexpr std::size_t kMaxRepeat = 1000;
inline constexpr double kMaxScriptRateHz = 10000.0;
inline constexpr double kMaxTrackSeconds = 600.0;
inline constexpr std::size_t kMaxScriptSamples = std::size_t{1} << 22;

// Parses smd-script/1. Errors are smd::Error{source, line, column, where = "track 1, action 2"}
// (1-based indices), located at the offending value.
Script parse_script(std::string_view text, const std::string& source);

// Where each synthesized action lies in its track (what recognition should report).
struct SynthesizedAction {
    std::size_t track = 0;
    std::string action;     // the action performed (for a role: the role's action, e.g. "Slapped")
    std::size_t first = 0;  // sample indices, inclusive
    std::size_t last = 0;
    std::vector<Token> emissions;
    Effort effort{};  // the script's, as given: what an Effort classifier should report
    std::string interaction{};  // "" for an action; the interaction whose role this performs
    std::size_t role = 0;       // that role's index
};

// Every track of the script, actions resolved against `library` (unknown action → smd::Error naming
// the track index, action index and name). The script's rate_hz overrides params.rate_hz; each track
// uses the seed params.seed + track index. `placed`, when given, receives every action's samples.
Take synthesize_script(const Script& script, const Library& library, const SynthParams& params,
                       std::vector<SynthesizedAction>* placed = nullptr);

// What recognition should report for a synthesized script (smd-synth --truth): per track, every
// placed action as an exact segment (times from the take's samples, the script's effort when it has
// one), and one interaction occurrence per set of role segments of one interaction, one segment per
// role on distinct tracks, whose times all overlap (thesis §6.2.2: the roles are performed together):
// tracks in role order, t0 / t1 the span of their times, as the Contexter writes it. Role segments are paired
// in time order, each role's earliest segment that still overlaps; one that pairs with none is
// still in its track's segments. `take` and `placed` are synthesize_script's results.
ActionList truth_actions(const Take& take, const std::vector<SynthesizedAction>& placed, const Library& library);

} // namespace smd::recognition
