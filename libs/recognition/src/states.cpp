// Behaviour constraints (thesis §6.3.3): a track's initial state, and the reachability and
// invertibility checks of smd-check over a library's pre- and post-conditions. Each action and each
// interaction role is a transition of one character's state; the reachable states are searched
// exactly over the joint space (a bit set per state) up to StateOptions::max_exact_variables
// variables, else per variable. Decisions: docs/decisions.md#633-behaviour-constraints
#include <smd/recognition/states.hpp>

#include <smd/error.hpp>
#include <smd/internal/json.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <set>
#include <utility>

namespace smd::recognition {

StateVariables initial_state(const Library& library, const Track& track) {
    StateVariables state = library.initial_state;
    if (track.extra_json.empty()) return state;
    const std::string where = "track '" + track.id + "'";
    const json::Json extras = json::parse_extras(track.extra_json, where);
    const auto found = extras.find("state");
    if (found == extras.end()) return state;
    const std::string at = json::member_where(where, "state");
    if (!found->is_object())
        throw Error(Location{{}, {}, {}, at},
                    std::string("expected an object of boolean state variables, got ") + found->type_name());
    for (const auto& [name, value] : found->items()) {
        if (name.empty()) throw Error(Location{{}, {}, {}, at}, "empty state variable name");
        if (!value.is_boolean())
            throw Error(Location{{}, {}, {}, json::member_where(at, name)},
                        "state variable '" + name + "' is true or false, got " + value.type_name());
        state[name] = value.get<bool>();
    }
    return state;
}

namespace {

// Adds `more` to `into`; false (and `conflict` named) when a variable is required both ways.
bool merge(StateVariables& into, const StateVariables& more, std::string* conflict) {
    bool ok = true;
    for (const auto& [name, value] : more) {
        const auto [it, inserted] = into.emplace(name, value);
        if (!inserted && it->second != value) {
            if (ok && conflict) *conflict = name;
            ok = false;
        }
    }
    return ok;
}

struct Conditions {
    StateVariables required;
    std::string conflict; // a variable required both true and false, "" when consistent
};

Conditions action_conditions(const ActionSpec& action) {
    Conditions c;
    merge(c.required, action.requires_state, nullptr);
    for (const Constraint& k : action.constraints)
        if (k.type == Constraint::Type::state)
            merge(c.required, k.requires_state, c.conflict.empty() ? &c.conflict : nullptr);
    return c;
}

Conditions role_conditions(const InteractionSpec& interaction, std::size_t role) {
    Conditions c;
    if (role >= interaction.roles.size()) return c;
    merge(c.required, interaction.roles[role].requires_state, nullptr);
    for (const Constraint& k : interaction.constraints)
        if (k.type == Constraint::Type::state && k.a >= 0 && static_cast<std::size_t>(k.a) == role)
            merge(c.required, k.requires_state, c.conflict.empty() ? &c.conflict : nullptr);
    return c;
}

} // namespace

std::optional<StateVariables> preconditions(const ActionSpec& action) {
    Conditions c = action_conditions(action);
    if (!c.conflict.empty()) return std::nullopt;
    return std::move(c.required);
}

std::optional<StateVariables> preconditions(const InteractionSpec& interaction, std::size_t role) {
    Conditions c = role_conditions(interaction, role);
    if (!c.conflict.empty()) return std::nullopt;
    return std::move(c.required);
}

bool satisfies(const StateVariables& state, const StateVariables& required) {
    return std::all_of(required.begin(), required.end(), [&](const auto& r) {
        const auto it = state.find(r.first);
        return (it != state.end() && it->second) == r.second;
    });
}

const char* to_string(StateFinding::Kind kind) noexcept {
    switch (kind) {
    case StateFinding::Kind::irreversible: return "irreversible";
    case StateFinding::Kind::unreachable: return "unreachable";
    }
    return "?";
}

const char* to_string(StateFinding::Cause cause) noexcept {
    switch (cause) {
    case StateFinding::Cause::none: return "none";
    case StateFinding::Cause::contradiction: return "contradiction";
    case StateFinding::Cause::value: return "value";
    case StateFinding::Cause::combination: return "combination";
    }
    return "?";
}

namespace {

constexpr std::size_t kHardMaxExactVariables = 24;

using Mask = std::uint32_t;

// One action or interaction role, as a change of one character's state.
struct Transition {
    std::string name;
    int interaction = -1; // index of the interaction for a role, −1 for an action
    Conditions pre;
    StateVariables post;
    Mask pre_mask = 0, pre_bits = 0, post_mask = 0, post_bits = 0; // exact search
};

Mask bit(std::size_t index) { return Mask{1} << index; }
std::size_t slot(bool value) { return value ? 1 : 0; }

bool holds(const Transition& t, Mask s) { return (s & t.pre_mask) == t.pre_bits; }
Mask apply(const Transition& t, Mask s) { return (s & ~t.post_mask) | t.post_bits; }

struct Model {
    std::vector<std::string> variables;
    std::map<std::string, std::size_t> index;
    std::vector<Transition> transitions;
    std::size_t interactions = 0;
    StateVariables initial;
};

Model build_model(const Library& library) {
    Model m;
    for (const ActionSpec& a : library.actions) {
        Transition t;
        t.name = a.name;
        t.pre = action_conditions(a);
        t.post = a.sets_state;
        m.transitions.push_back(std::move(t));
    }
    for (std::size_t i = 0; i < library.interactions.size(); ++i) {
        const InteractionSpec& inter = library.interactions[i];
        for (std::size_t k = 0; k < inter.roles.size(); ++k) {
            Transition t;
            t.name = inter.name + "/role " + std::to_string(k);
            t.interaction = static_cast<int>(i);
            t.pre = role_conditions(inter, k);
            t.post = inter.roles[k].sets_state;
            m.transitions.push_back(std::move(t));
        }
    }
    m.interactions = library.interactions.size();
    m.initial = library.initial_state;
    std::set<std::string> names;
    for (const auto& [name, value] : m.initial) names.insert(name);
    for (const Transition& t : m.transitions) {
        for (const auto& [name, value] : t.pre.required) names.insert(name);
        if (!t.pre.conflict.empty()) names.insert(t.pre.conflict);
        for (const auto& [name, value] : t.post) names.insert(name);
    }
    m.variables.assign(names.begin(), names.end());
    for (std::size_t v = 0; v < m.variables.size(); ++v) m.index[m.variables[v]] = v;
    return m;
}

bool initially(const Model& m, const std::string& variable) {
    const auto it = m.initial.find(variable);
    return it != m.initial.end() && it->second;
}

// What the search found, for the report: per transition, whether it is ever enabled, and whether
// it can change each of its post-condition variables; per variable, its reachable values.
struct Reach {
    std::vector<bool> enabled;
    std::vector<bool> holds_own;                      // its own pre-conditions hold in a reachable state
    std::vector<std::map<std::string, bool>> changes; // post variable → can be changed
    std::vector<std::array<bool, 2>> values;          // per variable: [false reachable, true reachable]
    std::vector<Mask> states;                         // exact: the reachable states
};

Reach search_exact(Model& m) {
    const std::size_t n = m.variables.size();
    for (Transition& t : m.transitions) {
        for (const auto& [name, value] : t.pre.required) {
            t.pre_mask |= bit(m.index.at(name));
            if (value) t.pre_bits |= bit(m.index.at(name));
        }
        for (const auto& [name, value] : t.post) {
            t.post_mask |= bit(m.index.at(name));
            if (value) t.post_bits |= bit(m.index.at(name));
        }
    }
    Mask start = 0;
    for (const auto& [name, value] : m.initial)
        if (value) start |= bit(m.index.at(name));

    std::vector<bool> seen(std::size_t{1} << n, false);
    Reach r;
    std::deque<Mask> queue;
    const auto reach = [&](Mask s) {
        if (seen[s]) return;
        seen[s] = true;
        r.states.push_back(s);
        queue.push_back(s);
    };
    std::vector<bool> active(m.transitions.size(), false);
    for (std::size_t t = 0; t < m.transitions.size(); ++t)
        active[t] = m.transitions[t].interaction < 0 && m.transitions[t].pre.conflict.empty();
    std::vector<bool> interaction_active(m.interactions, false);
    const auto holds_somewhere = [&](const Transition& t) {
        return t.pre.conflict.empty() &&
               std::any_of(r.states.begin(), r.states.end(), [&](Mask s) { return holds(t, s); });
    };

    reach(start);
    for (;;) {
        while (!queue.empty()) {
            const Mask s = queue.front();
            queue.pop_front();
            for (std::size_t t = 0; t < m.transitions.size(); ++t)
                if (active[t] && holds(m.transitions[t], s)) reach(apply(m.transitions[t], s));
        }
        // Interactions whose every role now holds in some reachable state start to run.
        std::vector<std::size_t> started;
        for (std::size_t i = 0; i < m.interactions; ++i) {
            if (interaction_active[i]) continue;
            bool all = true;
            for (const Transition& t : m.transitions)
                if (t.interaction == static_cast<int>(i) && !holds_somewhere(t)) all = false;
            if (!all) continue;
            interaction_active[i] = true;
            for (std::size_t t = 0; t < m.transitions.size(); ++t)
                if (m.transitions[t].interaction == static_cast<int>(i)) {
                    active[t] = true;
                    started.push_back(t);
                }
        }
        if (started.empty()) break;
        const std::vector<Mask> known = r.states;
        for (const std::size_t t : started)
            for (const Mask s : known)
                if (holds(m.transitions[t], s)) reach(apply(m.transitions[t], s));
    }

    r.enabled.assign(m.transitions.size(), false);
    r.holds_own.assign(m.transitions.size(), false);
    r.changes.resize(m.transitions.size());
    for (std::size_t t = 0; t < m.transitions.size(); ++t) {
        const Transition& tr = m.transitions[t];
        for (const auto& [name, value] : tr.post) r.changes[t][name] = false;
        r.holds_own[t] = holds_somewhere(tr);
        if (!active[t]) continue;
        for (const Mask s : r.states) {
            if (!holds(tr, s)) continue;
            r.enabled[t] = true;
            for (const auto& [name, value] : tr.post)
                if (((s & bit(m.index.at(name))) != 0) != value) r.changes[t][name] = true;
        }
    }
    r.values.assign(n, {false, false});
    for (const Mask s : r.states)
        for (std::size_t v = 0; v < n; ++v) r.values[v][slot((s & bit(v)) != 0)] = true;
    return r;
}

// Each variable's reachable values on their own: a transition may run when each of its required
// values is reachable (a role: when every role of its interaction may), and then adds its
// post-condition values. An over-approximation of the exact search.
Reach search_per_variable(const Model& m) {
    const std::size_t n = m.variables.size();
    Reach r;
    r.values.assign(n, {false, false});
    for (std::size_t v = 0; v < n; ++v) r.values[v][slot(initially(m, m.variables[v]))] = true;
    const auto may_hold = [&](const Transition& t) {
        return t.pre.conflict.empty() && std::all_of(t.pre.required.begin(), t.pre.required.end(), [&](const auto& p) {
                   return r.values[m.index.at(p.first)][slot(p.second)];
               });
    };
    r.enabled.assign(m.transitions.size(), false);
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<bool> interaction_ok(m.interactions, true);
        for (const Transition& t : m.transitions)
            if (t.interaction >= 0 && !may_hold(t)) interaction_ok[static_cast<std::size_t>(t.interaction)] = false;
        for (std::size_t t = 0; t < m.transitions.size(); ++t) {
            const Transition& tr = m.transitions[t];
            if (r.enabled[t] || !may_hold(tr)) continue;
            if (tr.interaction >= 0 && !interaction_ok[static_cast<std::size_t>(tr.interaction)]) continue;
            r.enabled[t] = true;
            changed = true;
        }
        for (std::size_t t = 0; t < m.transitions.size(); ++t) {
            if (!r.enabled[t]) continue;
            for (const auto& [name, value] : m.transitions[t].post) {
                bool& reached = r.values[m.index.at(name)][slot(value)];
                if (!reached) changed = true;
                reached = true;
            }
        }
    }
    r.holds_own.resize(m.transitions.size());
    r.changes.resize(m.transitions.size());
    for (std::size_t t = 0; t < m.transitions.size(); ++t) {
        const Transition& tr = m.transitions[t];
        r.holds_own[t] = may_hold(tr);
        for (const auto& [name, value] : tr.post) {
            const auto req = tr.pre.required.find(name);
            const bool no_op = req != tr.pre.required.end() && req->second == value;
            r.changes[t][name] = r.enabled[t] && !no_op && r.values[m.index.at(name)][slot(!value)];
        }
    }
    return r;
}

} // namespace

StateAnalysis check_states(const Library& library, const StateOptions& options) {
    Model m = build_model(library);
    StateAnalysis out;
    out.variables = m.variables;
    const std::size_t limit = std::min(options.max_exact_variables, kHardMaxExactVariables);
    out.exact = m.variables.size() <= limit;
    Reach r = out.exact ? search_exact(m) : search_per_variable(m);
    if (out.exact) out.reachable_states = r.states.size();

    // Every value some post-condition sets, for "nothing sets it back" and "never set".
    std::set<std::pair<std::string, bool>> set_somewhere;
    for (const Transition& t : m.transitions)
        for (const auto& entry : t.post) set_somewhere.insert(entry);

    for (std::size_t t = 0; t < m.transitions.size(); ++t)
        for (const auto& [name, value] : m.transitions[t].post) {
            if (!r.changes[t].at(name) || set_somewhere.count({name, !value}) != 0) continue;
            StateFinding f;
            f.kind = StateFinding::Kind::irreversible;
            f.name = m.transitions[t].name;
            f.variable = name;
            f.value = value;
            out.findings.push_back(std::move(f));
        }

    for (std::size_t t = 0; t < m.transitions.size(); ++t) {
        const Transition& tr = m.transitions[t];
        if (r.enabled[t]) continue;
        StateFinding f;
        f.kind = StateFinding::Kind::unreachable;
        f.name = tr.name;
        f.required = tr.pre.required;
        if (!tr.pre.conflict.empty()) {
            f.cause = StateFinding::Cause::contradiction;
            f.variable = tr.pre.conflict;
        } else {
            const auto unreached = std::find_if(tr.pre.required.begin(), tr.pre.required.end(), [&](const auto& p) {
                return !r.values[m.index.at(p.first)][slot(p.second)];
            });
            if (unreached != tr.pre.required.end()) {
                f.cause = StateFinding::Cause::value;
                f.variable = unreached->first;
                f.value = unreached->second;
                f.never_set = set_somewhere.count(*unreached) == 0 && initially(m, f.variable) != f.value;
            } else if (r.holds_own[t]) {
                continue; // a role blocked by another role of its interaction, reported there
            } else {
                f.cause = StateFinding::Cause::combination;
            }
        }
        out.findings.push_back(std::move(f));
    }
    return out;
}

namespace {

const char* text(bool value) { return value ? "true" : "false"; }

std::string assignment(const std::string& variable, bool value) { return variable + "=" + text(value); }

std::string assignments(const StateVariables& state) {
    std::string out;
    for (const auto& [name, value] : state) out += (out.empty() ? "" : ", ") + assignment(name, value);
    return out;
}

std::string describe(const StateAnalysis& a) {
    return std::to_string(a.variables.size()) + (a.variables.size() == 1 ? " variable" : " variables") +
           (a.exact ? " (exact search, " + std::to_string(a.reachable_states) + " reachable states)"
                    : " (per-variable over-approximation)");
}

} // namespace

std::string format_state_report(const StateAnalysis& analysis) {
    if (analysis.variables.empty()) return "States: no state variables.\n";
    if (analysis.findings.empty()) return "States: " + describe(analysis) + ", no problems.\n";
    const std::size_t n = analysis.findings.size();
    std::string out =
        "States: " + describe(analysis) + ", " + std::to_string(n) + (n == 1 ? " problem:\n" : " problems:\n");
    for (const StateFinding& f : analysis.findings) {
        const std::string name = "'" + f.name + "'";
        if (f.kind == StateFinding::Kind::irreversible) {
            out += "irreversible: " + name + " sets " + assignment(f.variable, f.value) +
                   " and no action or role sets it back to " + text(!f.value) + "\n";
            continue;
        }
        switch (f.cause) {
        case StateFinding::Cause::contradiction:
            out += "unreachable: " + name + " requires " + f.variable +
                   " both true and false (its pre-conditions contradict each other)\n";
            break;
        case StateFinding::Cause::value:
            out += "unreachable: " + name + " requires " + assignment(f.variable, f.value) +
                   ", which no character ever has: ";
            out += f.never_set ? "nothing sets it to " + std::string(text(f.value)) + " and it starts " +
                                     text(!f.value)
                               : "it starts " + std::string(text(!f.value)) + " and what sets it to " +
                                     text(f.value) + " can never run";
            out += "\n";
            break;
        case StateFinding::Cause::combination:
        case StateFinding::Cause::none:
            out += "unreachable: " + name + " requires " + assignments(f.required) +
                   ": each holds in some reachable state, never all at once\n";
            break;
        }
        if (f.cause == StateFinding::Cause::value) out += "  requires: " + assignments(f.required) + "\n";
    }
    return out;
}

std::string format_report_json(const std::vector<Finding>& overlaps, const StateAnalysis& states) {
    using nlohmann::ordered_json;
    ordered_json doc = ordered_json::parse(format_report_json(overlaps));
    ordered_json list = ordered_json::array();
    for (const StateFinding& f : states.findings) {
        ordered_json item;
        item["kind"] = to_string(f.kind);
        item["name"] = f.name;
        item["variable"] = f.variable.empty() ? ordered_json(nullptr) : ordered_json(f.variable);
        const bool has_value = f.kind == StateFinding::Kind::irreversible || f.cause == StateFinding::Cause::value;
        item["value"] = has_value ? ordered_json(f.value) : ordered_json(nullptr);
        if (f.kind == StateFinding::Kind::unreachable) {
            item["cause"] = to_string(f.cause);
            item["never_set"] = f.never_set;
            item["requires"] = ordered_json::object();
            for (const auto& [name, value] : f.required) item["requires"][name] = value;
        }
        list.push_back(std::move(item));
    }
    ordered_json s;
    s["clean"] = states.findings.empty();
    s["exact"] = states.exact;
    s["variables"] = states.variables;
    s["reachable_states"] = states.exact ? ordered_json(states.reachable_states) : ordered_json(nullptr);
    s["findings"] = std::move(list);
    doc["clean"] = doc["clean"].get<bool>() && states.findings.empty();
    doc["states"] = std::move(s);
    return doc.dump(2) + "\n";
}

} // namespace smd::recognition
