#pragma once
// Library authoring (thesis §4.2.5 with §4.2.4's checks): put a learned action into a library and
// say what it does to the others — what smd-learn does after learning a pattern.

#include <smd/library.hpp>
#include <smd/recognition/overlap.hpp>

#include <string>
#include <vector>

namespace smd::recognition {

struct AuthoringResult {
    Library library;                 // with the action added (last) or replaced (in place)
    bool replaced = false;
    std::vector<Finding> findings;   // check_library findings that involve the action
    // Existing actions the change leaves with no word of their own (they were not shadowed before),
    // and — as its own entry — the action itself when it has none.
    std::vector<Shadowed> newly_shadowed;
};

// Adds `action` to `library`, replacing an action of the same name in place (its position decides
// exact ties, so a replacement keeps it; a new action goes last, after the actions it might shadow).
// Throws smd::Error when the pattern does not compile or a check exceeds its limits.
AuthoringResult put_action(const Library& library, const ActionSpec& action, const OverlapOptions& options = {});

// What smd-learn tells the user: the action's pattern, whether it was added or replaced, the overlap
// findings (format_report) and the actions left unrecognizable.
std::string format_authoring(const AuthoringResult& result, const ActionSpec& action);

} // namespace smd::recognition
