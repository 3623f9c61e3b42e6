// Overlap checks (thesis §4.2.4) and looping actions (§4.5). §4.2.4 checks whether two action
// patterns share a word the classical way: Thompson NFA → DFA (Pattern::compile), complement, product
// automaton, emptiness, and reverts the intersection automaton into a regular expression (to_regex,
// by state elimination). Proper-prefix relations (a word of A that a word of B extends) are found as
// L(A) ∩ Prefixes⁺(L(B)), since they decide longest-match outcomes in a stream. §4.5's "loop" actions
// are checked through their loop_closure. Those automaton operations are in automaton_ops.cpp.
#include <smd/recognition/automaton_ops.hpp>
#include <smd/recognition/overlap.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <utility>

namespace smd::recognition {

namespace {

using State = Dfa::State;

std::size_t at(State s, int t) { return static_cast<std::size_t>(s) * kTokenCount + static_cast<std::size_t>(t); }

// The table of `d` with another start state.
Dfa with_start(const Dfa& d, State start) {
    std::vector<State> next(d.state_count() * kTokenCount);
    std::vector<bool> accepting(d.state_count());
    for (State s = 0; s < d.state_count(); ++s) {
        accepting[s] = d.accepting(s);
        for (int t = 0; t < kTokenCount; ++t) next[at(s, t)] = d.next(s, static_cast<Token>(t));
    }
    return Dfa::from_table(std::move(next), std::move(accepting), start);
}

} // namespace

const char* to_string(Finding::Kind kind) noexcept {
    switch (kind) {
    case Finding::Kind::intersect: return "intersect";
    case Finding::Kind::subset: return "subset";
    case Finding::Kind::equal: return "equal";
    case Finding::Kind::prefix: return "prefix";
    }
    return "?";
}

namespace {

struct Item {
    std::string name;
    Dfa dfa;               // non-empty words
    int interaction = -1;  // index of the interaction for a role, −1 for an action
    std::string performs;  // role: the action it performs
};

void set_regex(Finding& f, const Dfa& language, std::size_t max_length) {
    const std::optional<std::string> regex = to_regex(language, max_length);
    f.regex_too_long = !regex.has_value();
    f.intersection_regex = regex.value_or("");
}

bool skipped(const Item& x, const Item& y) {
    if (x.interaction >= 0 && x.interaction == y.interaction) return true;
    if (x.interaction >= 0 && y.interaction < 0 && x.performs == y.name) return true;
    if (y.interaction >= 0 && x.interaction < 0 && y.performs == x.name) return true;
    return false;
}

} // namespace

std::vector<Shadowed> shadowed_actions(const Library& library, const OverlapOptions& options) {
    std::vector<Dfa> languages;
    for (const ActionSpec& a : library.actions) {
        Dfa d = Pattern::compile(a.pattern, a.name, options.pattern).dfa();
        if (a.loop) d = loop_closure(d, options.max_loop_states);
        languages.push_back(without_empty_word(d));
    }
    std::vector<Shadowed> out;
    for (std::size_t i = 0; i < languages.size(); ++i) {
        if (languages[i].empty()) continue;  // accepts nothing: a pattern problem, not shadowing
        Dfa left = languages[i];
        Shadowed s{library.actions[i].name, {}};
        for (std::size_t j = 0; j < i && !left.empty(); ++j) {
            if (languages[j].intersect(left, options.max_product_states).empty()) continue;
            s.by.push_back(library.actions[j].name);
            left = left.intersect(languages[j].complement(), options.max_product_states).minimized();
        }
        if (left.empty()) out.push_back(std::move(s));
    }
    return out;
}

std::vector<Finding> check_library(const Library& library, const OverlapOptions& options) {
    std::vector<Item> items;
    for (const ActionSpec& a : library.actions) {
        Dfa d = Pattern::compile(a.pattern, a.name, options.pattern).dfa();
        if (a.loop) d = loop_closure(d, options.max_loop_states);
        items.push_back({a.name, without_empty_word(d), -1, {}});
    }
    if (options.roles)
        for (std::size_t i = 0; i < library.interactions.size(); ++i) {
            const InteractionSpec& inter = library.interactions[i];
            for (std::size_t k = 0; k < inter.roles.size(); ++k) {
                const std::string name = inter.name + "/role " + std::to_string(k);
                const Dfa d = Pattern::compile(inter.roles[k].pattern, name, options.pattern).dfa();
                items.push_back({name, without_empty_word(d), static_cast<int>(i), inter.roles[k].action});
            }
        }
    std::vector<Dfa> prefixes;
    if (options.prefixes)
        for (const Item& item : items) prefixes.push_back(proper_prefixes(item.dfa));

    std::vector<Finding> findings;
    const auto prefix_finding = [&](const Item& x, const Item& y, const Dfa& y_prefixes) {
        const Dfa p = x.dfa.intersect(y_prefixes, options.max_product_states);
        if (p.empty()) return;
        Finding f;
        f.kind = Finding::Kind::prefix;
        f.a = x.name;
        f.b = y.name;
        f.witness = p.shortest_word().value_or(std::vector<Token>{});
        State s = y.dfa.start();
        for (const Token t : f.witness) s = y.dfa.next(s, t);
        f.continuation = without_empty_word(with_start(y.dfa, s)).shortest_word().value_or(std::vector<Token>{});
        set_regex(f, p, options.max_regex_length);
        findings.push_back(std::move(f));
    };
    for (std::size_t i = 0; i < items.size(); ++i)
        for (std::size_t j = i + 1; j < items.size(); ++j) {
            const Item& x = items[i];
            const Item& y = items[j];
            if (skipped(x, y)) continue;
            const Dfa both = x.dfa.intersect(y.dfa, options.max_product_states);
            if (!both.empty()) {
                Finding f;
                f.a = x.name;
                f.b = y.name;
                const bool x_in_y = x.dfa.subset_of(y.dfa);
                const bool y_in_x = y.dfa.subset_of(x.dfa);
                if (x_in_y && y_in_x) {
                    f.kind = Finding::Kind::equal;
                } else if (x_in_y || y_in_x) {
                    f.kind = Finding::Kind::subset;
                    if (y_in_x) std::swap(f.a, f.b);
                } else {
                    f.kind = Finding::Kind::intersect;
                }
                f.witness = both.shortest_word().value_or(std::vector<Token>{});
                set_regex(f, both, options.max_regex_length);
                findings.push_back(std::move(f));
            }
            if (options.prefixes) {
                prefix_finding(x, y, prefixes[j]);
                prefix_finding(y, x, prefixes[i]);
            }
        }
    return findings;
}

namespace {

std::string words(const std::vector<Token>& w) { return w.empty() ? "(the empty word)" : format_tokens(w); }

std::string regex_text(const Finding& f) { return f.regex_too_long ? "(too long)" : f.intersection_regex; }

} // namespace

std::string format_report(const std::vector<Finding>& findings) {
    if (findings.empty()) return "No overlaps.\n";
    std::size_t common = 0;
    for (const Finding& f : findings)
        if (f.kind != Finding::Kind::prefix) ++common;
    std::string out = std::to_string(findings.size()) + (findings.size() == 1 ? " overlap" : " overlaps") + " (" +
                      std::to_string(common) + " with common words, " + std::to_string(findings.size() - common) +
                      " prefix relations):\n";
    for (const Finding& f : findings) {
        const std::string a = "'" + f.a + "'";
        const std::string b = "'" + f.b + "'";
        switch (f.kind) {
        case Finding::Kind::intersect:
            out += "intersect: " + a + " and " + b + " share words, e.g. " + words(f.witness) + "\n";
            out += "  common words: " + regex_text(f) + "\n";
            break;
        case Finding::Kind::subset:
            out += "subset: every word of " + a + " is a word of " + b + ", e.g. " + words(f.witness) + "\n";
            out += "  words of " + a + ": " + regex_text(f) + "\n";
            break;
        case Finding::Kind::equal:
            out += "equal: " + a + " and " + b + " accept the same words, e.g. " + words(f.witness) + "\n";
            out += "  words: " + regex_text(f) + "\n";
            break;
        case Finding::Kind::prefix:
            out += "prefix: a word of " + a + " is a proper prefix of a word of " + b + ": " + words(f.witness) +
                   ", then " + words(f.continuation) + " completes " + b + "\n";
            out += "  such words of " + a + ": " + regex_text(f) + "\n";
            break;
        }
    }
    return out;
}

std::string format_report_json(const std::vector<Finding>& findings) {
    using nlohmann::ordered_json;
    const auto names = [](const std::vector<Token>& w) {
        ordered_json list = ordered_json::array();
        for (const Token t : w) list.push_back(token_name(t));
        return list;
    };
    ordered_json list = ordered_json::array();
    for (const Finding& f : findings) {
        ordered_json item;
        item["kind"] = to_string(f.kind);
        item["a"] = f.a;
        item["b"] = f.b;
        item["witness"] = names(f.witness);
        if (f.kind == Finding::Kind::prefix) item["continuation"] = names(f.continuation);
        item["intersection"] = f.regex_too_long ? ordered_json(nullptr) : ordered_json(f.intersection_regex);
        list.push_back(std::move(item));
    }
    ordered_json doc;
    doc["clean"] = findings.empty();
    doc["findings"] = std::move(list);
    return doc.dump(2) + "\n";
}

} // namespace smd::recognition
