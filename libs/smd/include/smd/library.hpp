#pragma once
// The action library model (format smd-library/1, docs/formats.md#action-library--smd-library1-libraryjson):
// what can be recognized and how it is animated. Thesis §4.1.2 (action types), §6.2.1 (interactions),
// §6.3 (constraints).

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace smd {

struct ClipRef {
    std::string file;       // glTF/BVH file, relative to the library file's folder
    std::string animation;  // animation (clip) name inside it
    friend bool operator==(const ClipRef&, const ClipRef&) = default;
};

// Hall's proxemic zones (§6.3.1): thresholds are multiples of r_i + r_j (1, 2, 4, 8).
enum class Zone { intimate, personal, social, public_zone }; // Hall's four ("public" is a keyword)

// The bounding-sphere radius (m) of the bundled mannequin's rest pose (smd::animation::
// rest_bounding_radius; tests/animation checks the two agree): r_i of a character nobody named, so
// that recognition without a character reads Hall's zones as smd-transfer's default scene does.
inline constexpr double kDefaultCharacterRadius = 0.95;

// One interaction constraint (§6.3). Indices refer to the interaction's roles.
struct Constraint {
    enum class Type {
        distance,    // D(a, b, zone) or D(a, b, max_distance metres)
        view,        // V(from, to, γ): dot(P_to − P_from, F_from) ≥ min_dot
        mutual_view, // MV(a, b, β): dot(F_a, F_b) ≤ max_dot
        state,       // §6.3.3: role `a` must have the boolean state variables in `requires`
        speed        // §6.2.1: role `a`'s mean ground speed (m/s) over the segment within [min_speed, max_speed]
    };
    Type type = Type::distance;
    int a = 0;                              // Distance, MutualView, State; View: from
    int b = 1;                              // Distance, MutualView; View: to
    std::optional<Zone> zone;               // Distance: zone, or
    std::optional<double> max_distance;     // Distance: explicit metres
    double min_dot = 0.0;                   // View
    double max_dot = 0.0;                   // MutualView
    std::map<std::string, bool> requires_state;  // State
    std::optional<double> min_speed;             // Speed (m/s, in the scene), at least one of the two
    std::optional<double> max_speed;
};

struct ActionSpec {
    std::string name;
    std::string pattern;     // token regular expression (syntax in docs/formats.md), checked by libs/recognition
    bool cyclic = false;     // §4.1.2
    bool in_place = false;
    bool jumping = false;
    bool loop = false;       // §4.5: the pattern may start at any cyclic shift
    // §5.4.3: Weight's motion scale is partial (spine and primary bones) except for actions whose
    // motion those bones do not carry — "the Stomp animation as well as the Raise One Arm, Point,
    // Dismiss" — which scale every bone ("weight_scale": "full" in the library).
    bool full_weight_scale = false;
    std::optional<ClipRef> clip;
    std::map<std::string, bool> requires_state;  // §6.3.3 pre-conditions ("requires")
    std::map<std::string, bool> sets_state;      // §6.3.3 post-conditions ("sets")
    // §6.2.1: constraints on the action's own segment (role 0 = the track performing it): `speed`,
    // and `state` (the same as `requires`). Distance and view constraints need two roles.
    std::vector<Constraint> constraints;
    // Example paths of a learned action, for the template check that ranks the actions a segment
    // may be (libs/recognition templates.hpp defines the points: 6 numbers each, position and
    // rotation in the gesture's own frame and size). Empty for hand-written actions.
    std::vector<std::vector<std::array<double, 6>>> templates;
    std::string extra_json;  // unknown members, kept verbatim ("" = none)
};

inline constexpr std::size_t kMaxTemplates = 64;         // per action
inline constexpr std::size_t kMaxTemplatePoints = 1024;  // per template

struct RoleSpec {
    std::string action;   // the action each role's character performs (animated clip)
    std::string pattern;  // token expression that role's track must match
    std::map<std::string, bool> requires_state;  // §6.3.3 pre-conditions of the role's character
    std::map<std::string, bool> sets_state;      // §6.3.3 post-conditions, applied at the interaction's end
};

// §6.2.2: a joint of one role's character touches a joint of another's while the interaction plays
// (Kiss: lips on lips; Slap: the slapping palm on the slapped cheek). The time is a point within a
// stage of role `a`'s clip; the target both joints are brought to lies on the segment between them
// where they are at that time: `target` says where (linked constraints, §6.2.2: their mean, or the
// one role's joint the other reaches), moved towards the other end when that is out of reach.
struct ContactSpec {
    struct End {
        int role = 0;
        std::vector<std::string> joints; // the first of these the character has (e.g. "Lips", "Head")
        friend bool operator==(const End&, const End&) = default;
    };
    enum class Target { mean, a, b };
    End a, b;
    std::string stage = "execution"; // of role a's clip: preparation ... transition
    double phase = 0.5;              // 0 = the stage's start, 1 = its end
    Target target = Target::mean;
    friend bool operator==(const ContactSpec&, const ContactSpec&) = default;
};

// §6.2.2 method 1: where one role's character stands at the interaction's first frame relative to
// role 0's (the reference), as a multi-character animation of the interaction holds it: `offset`
// (m) from role 0's root ground point in role 0's character frame (+X left, +Y up, +Z front), and
// its facing `yaw` (rad about +Y) relative to role 0's. smd-transfer walks the other roles there.
struct RolePlacement {
    int role = 1;
    std::array<double, 3> offset{0.0, 0.0, 0.0};
    double yaw = 0.0;
    friend bool operator==(const RolePlacement&, const RolePlacement&) = default;
};

struct InteractionSpec {
    std::string name;
    std::vector<RoleSpec> roles;
    std::vector<Constraint> constraints;
    std::vector<ContactSpec> contacts; // §6.2.2, played by smd-transfer
    std::vector<RolePlacement> placement; // §6.2.2 method 1: every role but 0, or none
    // How smd-transfer plays it by default: "" (its own default), "contacts" (method 2) or
    // "placement" (method 1, needs `placement`).
    std::string method;
    bool any_constraint = false;  // §6.2: constraints combined by intersection (default) or union
    std::string extra_json;
};

struct Library {
    std::vector<ActionSpec> actions;
    std::vector<InteractionSpec> interactions;
    // §6.3.3: every character's boolean state variables at the start of a take ("initial_state");
    // a take's track may override some (Track::initial_state). A variable nobody sets is false.
    std::map<std::string, bool> initial_state;
    std::string extra_json;

    const ActionSpec* find_action(const std::string& name) const noexcept;
};

const char* to_string(Zone zone) noexcept;
const char* to_string(Constraint::Type type) noexcept;
const char* to_string(ContactSpec::Target target) noexcept;

} // namespace smd
