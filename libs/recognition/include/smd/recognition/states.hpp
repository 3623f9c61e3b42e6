#pragma once
// Behaviour constraints (thesis §6.3.3): every character has boolean state variables; actions and
// interaction roles have pre-conditions (`requires`, plus `state` constraints) and post-conditions
// (`sets`, applied at their end). This file gives a track's initial state and the library checks
// smd-check runs over them. Decisions: docs/decisions.md#633-behaviour-constraints
//
// The checks, over the variables the library mentions (a variable never given is false):
//  - irreversible: a post-condition v := x that can change v (its action or role runs in some
//    reachable state where v is !x) while no action or role sets v to !x. §6.3.3 asks every change
//    to be invertible; "invertible" is taken to mean that something sets the variable back — whether
//    that something can run is the next check's business.
//  - unreachable: an action or role whose pre-conditions never all hold in a reachable state. The
//    reachable states are a fixpoint from the library's initial_state over every action's and
//    role's post-conditions. Characters are independent and as many as needed, all starting from
//    initial_state; an interaction runs when each of its roles' pre-conditions holds in some
//    reachable state (another character can be brought there), and each role's post-conditions
//    change its own character. With at most StateOptions::max_exact_variables variables the
//    joint state space is searched exactly; above, each variable's reachable values are computed on
//    their own (an over-approximation: a pre-condition needing two values no state has together is
//    then not reported, and irreversible may report a change that cannot in fact happen).
// An interaction whose roles are not all enabled reports only the roles that are not (the others
// are blocked by them).

#include <smd/library.hpp>
#include <smd/recognition/overlap.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace smd::recognition {

using StateVariables = std::map<std::string, bool>;

// A track's state at the start of its take: the library's initial_state, overridden by the track's
// optional "state" member (an object of booleans, kept in Track::extra_json by the take reader).
// Throws smd::Error naming the track and the variable when "state" is not an object of booleans
// (no file: callers add it, e.g. with smd::within_file).
StateVariables initial_state(const Library& library, const Track& track);

// All pre-conditions of an action (its `requires` and its own `state` constraints) or of role
// `role` of an interaction (the role's `requires` and the interaction's `state` constraints on that
// role). std::nullopt when they require a variable both true and false.
std::optional<StateVariables> preconditions(const ActionSpec& action);
std::optional<StateVariables> preconditions(const InteractionSpec& interaction, std::size_t role);

// Whether `state` satisfies `required` (a variable missing from `state` is false).
bool satisfies(const StateVariables& state, const StateVariables& required);

struct StateFinding {
    enum class Kind {
        irreversible, // `name` sets `variable` to `value` and no action or role sets it back to !value
        unreachable   // `name`'s pre-conditions never all hold
    };
    enum class Cause {
        none,          // irreversible
        contradiction, // the pre-conditions require `variable` both true and false
        value,         // no reachable state has `variable` == `value`, which it requires
        combination    // each required value is reachable, never all at once (exact search only)
    };
    Kind kind = Kind::irreversible;
    Cause cause = Cause::none;
    std::string name;     // action name, or "Interaction/role k" (k 0-based) as in overlap findings
    std::string variable; // irreversible, contradiction, value; "" for combination
    bool value = false;   // irreversible: the value set; value: the value required
    // value: no action or role sets `variable` to `value` at all and the initial state does not
    // give it (a variable required but never set, nor given by initial_state).
    bool never_set = false;
    StateVariables required; // unreachable: every pre-condition (contradiction: the consistent part)
};

const char* to_string(StateFinding::Kind kind) noexcept;   // "irreversible", "unreachable"
const char* to_string(StateFinding::Cause cause) noexcept; // "none", "contradiction", "value", "combination"

inline constexpr std::size_t kMaxExactStateVariables = 16;

struct StateOptions {
    std::size_t max_exact_variables = kMaxExactStateVariables; // joint search up to 2^this states
};

struct StateAnalysis {
    std::vector<std::string> variables; // every variable the library mentions, in name order
    bool exact = true;                  // joint state space searched (else per-variable)
    std::size_t reachable_states = 0;   // exact: how many states are reachable; 0 otherwise
    // Irreversible findings (library order: actions, then interaction roles; each one's variables in
    // name order), then unreachable ones (the same order).
    std::vector<StateFinding> findings;
};

// Throws nothing for a library the reader accepted (a max_exact_variables above 24 is taken as 24).
StateAnalysis check_states(const Library& library, const StateOptions& options = {});

// Human-readable report: "States: ..." then one line (or two) per finding.
std::string format_state_report(const StateAnalysis& analysis);
// format_report_json(overlaps) with "states": {"clean", "exact", "variables", "reachable_states"
// (null when not exact), "findings": [{"kind", "name", "variable", "value", and for unreachable
// "cause", "never_set", "requires"}]}; "clean" is false when either has findings.
std::string format_report_json(const std::vector<Finding>& overlaps, const StateAnalysis& states);

} // namespace smd::recognition
