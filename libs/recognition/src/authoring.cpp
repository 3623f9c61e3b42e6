// Library authoring: adding or replacing a learned action and reporting its overlaps (thesis
// §4.2.4) and the actions it would make unrecognizable. "Unrecognizable" follows the Matcher's own
// rule (maximal munch, exact ties to library order): an action none of whose words survives the
// actions before it can never win a match when its doodle is followed by a pause.

#include <smd/recognition/authoring.hpp>
#include <smd/recognition/pattern.hpp>

#include <algorithm>

namespace smd::recognition {

AuthoringResult put_action(const Library& library, const ActionSpec& action, const OverlapOptions& options) {
    (void)Pattern::compile(action.pattern, action.name, options.pattern); // located error first
    AuthoringResult out;
    out.library = library;
    const auto same = std::find_if(out.library.actions.begin(), out.library.actions.end(),
                                   [&](const ActionSpec& a) { return a.name == action.name; });
    if (same != out.library.actions.end()) {
        ActionSpec merged = action;
        // Keep what the library says beyond the pattern: how it is animated, its states.
        if (!merged.clip) merged.clip = same->clip;
        if (merged.requires_state.empty()) merged.requires_state = same->requires_state;
        if (merged.sets_state.empty()) merged.sets_state = same->sets_state;
        if (merged.extra_json.empty()) merged.extra_json = same->extra_json;
        *same = merged;
        out.replaced = true;
    } else {
        out.library.actions.push_back(action);
    }

    std::vector<std::string> before;
    for (const Shadowed& s : shadowed_actions(library, options))
        before.push_back(s.action);
    for (Shadowed& s : shadowed_actions(out.library, options)) {
        const bool was = std::find(before.begin(), before.end(), s.action) != before.end();
        if (s.action == action.name || !was) out.newly_shadowed.push_back(std::move(s));
    }
    for (Finding& f : check_library(out.library, options))
        if (f.a == action.name || f.b == action.name) out.findings.push_back(std::move(f));
    return out;
}

std::string format_authoring(const AuthoringResult& result, const ActionSpec& action) {
    std::string out = (result.replaced ? "Replaced " : "Added ") + action.name + ": " + action.pattern + "\n";
    for (const Shadowed& s : result.newly_shadowed) {
        std::string by;
        for (const std::string& b : s.by)
            by += (by.empty() ? "" : ", ") + b;
        out += s.action == action.name ? "Never recognized: every doodle of " + s.action + " also reads as " + by + "\n"
                                       : "Unrecognizable: every doodle of " + s.action + " now reads as " + by + "\n";
    }
    if (result.findings.empty()) return out + "No overlap with other actions.\n";
    return out + format_report(result.findings);
}

} // namespace smd::recognition
