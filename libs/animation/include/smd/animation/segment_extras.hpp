#pragma once
// The `extras.segments` contract of a transferred scene (docs/formats.md, "Transferred scene"): what
// each character's animation, and the `scene` animation, record of the action segments they play, so
// that a viewer can draw the timeline. One encoder and one decoder of it.

#include <smd/effort.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace smd::animation {

// One played segment. Written as {"action", "clip", "t0", "t1", "effort"?, "cycles"?,
// "last_cycle_fraction"?, "character"?}; members at their default are left out.
struct SegmentRecord {
    std::string action;
    std::string clip;                 // the animation played for it ("" = not recorded)
    double t0 = 0.0, t1 = 0.0;        // output seconds
    std::optional<Effort> effort;     // absent or neutral = not written
    std::size_t cycles = 1;           // pieces the segment was cut into (cyclic actions)
    double last_cycle_fraction = 1.0; // motion scale of the last one
    std::string character;            // the scene's list only: the character node that plays it

    friend bool operator==(const SegmentRecord&, const SegmentRecord&) = default;
};

// A contact the scene holds: at output time `t` the two nodes (as named in the written file) touch.
// Written as {"t", "a": {"node"}, "b": {"node"}}.
struct ContactRecord {
    double t = 0.0;
    std::string a, b;
    friend bool operator==(const ContactRecord&, const ContactRecord&) = default;
};

// One interaction as the scene plays it (thesis §6.2.2), in the `scene` animation's extras:
// {"interaction", "tracks": [character node names, in role order], "t0", "t1" (output seconds),
//  "method", "contacts": [...]}. `method` is "contacts" when the characters' clips were adapted so
// that the interaction's contacts hold (§6.2.2 method 2), "synchronized" when not: each role's clip
// plays where its character stands, as the thesis's §6.5 results were made ("well adapted
// animations which are assumed to be synchronized"), "placement" when method 1 walked the movers
// to the interaction's relative placement first (smd/story/placement.hpp; contacts then held too).
struct InteractionRecord {
    std::string interaction;
    std::vector<std::string> characters;
    double t0 = 0.0, t1 = 0.0;
    std::string method = "synchronized";
    std::vector<ContactRecord> contacts;

    friend bool operator==(const InteractionRecord&, const InteractionRecord&) = default;
};

// {"take"?: take, "segments": [...], "interactions"?: [...]} as compact JSON (`take` empty and
// `interactions` empty = left out).
std::string segments_extras_json(std::span<const SegmentRecord> segments, const std::string& take = {},
                                 std::span<const InteractionRecord> interactions = {});

// The interactions of a scene's extras ("" or none: empty). Throws Error at `where` of `file` for a
// record without an interaction name, tracks, or finite t0 <= t1, or a contact without a finite
// time and two node names.
std::vector<InteractionRecord> read_interaction_extras(const std::string& extras_json, const std::string& file,
                                                       const std::string& where);

// The segments of an animation's extras (a JSON object's text; "" = none): an empty list when it
// has no "segments". Throws Error at `where` ("animation 'scene'") of `file` when a segment lacks an
// action name or finite t0 <= t1, its effort is not one (finite values in [-1, 1], as in action
// lists), or cycles or fraction is not a number. Other members of a segment are ignored.
std::vector<SegmentRecord> read_segments_extras(const std::string& extras_json, const std::string& file,
                                                const std::string& where);

} // namespace smd::animation
