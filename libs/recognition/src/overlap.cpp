// Overlap checks (thesis §4.2.4) and looping actions (§4.5). §4.2.4 checks whether two action
// patterns share a word the classical way: Thompson NFA → DFA (Pattern::compile), complement, product
// automaton, emptiness, and reverts the intersection automaton into a regular expression; here by
// state elimination (a generalized NFA whose edges carry expressions, eliminating the state with the
// fewest in × out edges first), which gives the thesis's T_Z* T_Y+ for T_Z* T_Y+ T_X* ∩ T_Z* T_Y+.
// Proper-prefix relations (a word of A that a word of B extends) are found as L(A) ∩ Prefixes⁺(L(B)),
// since they decide longest-match outcomes in a stream. §4.5's "loop" actions accept every cyclic
// shift of their pattern: the subset construction of an NFA that guesses the state q where the
// shifted word's second part starts (v from q to acceptance, then u from the start back to q).
#include <smd/recognition/overlap.hpp>

#include <smd/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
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

Dfa without_empty_word(const Dfa& dfa) {
    if (!dfa.accepting(dfa.start())) return dfa.minimized();
    // A fresh non-accepting copy of the start state becomes the start.
    const std::size_t n = dfa.state_count();
    std::vector<State> next((n + 1) * kTokenCount);
    std::vector<bool> accepting(n + 1, false);
    for (State s = 0; s < n; ++s) {
        accepting[s] = dfa.accepting(s);
        for (int t = 0; t < kTokenCount; ++t) next[at(s, t)] = dfa.next(s, static_cast<Token>(t));
    }
    const auto fresh = static_cast<State>(n);
    for (int t = 0; t < kTokenCount; ++t) next[at(fresh, t)] = dfa.next(dfa.start(), static_cast<Token>(t));
    return Dfa::from_table(std::move(next), std::move(accepting), fresh).minimized();
}

Dfa proper_prefixes(const Dfa& dfa) {
    std::vector<State> next(dfa.state_count() * kTokenCount);
    std::vector<bool> accepting(dfa.state_count(), false);
    for (State s = 0; s < dfa.state_count(); ++s)
        for (int t = 0; t < kTokenCount; ++t) {
            const State n = dfa.next(s, static_cast<Token>(t));
            next[at(s, t)] = n;
            if (dfa.live(n)) accepting[s] = true;
        }
    return Dfa::from_table(std::move(next), std::move(accepting), dfa.start()).minimized();
}

Dfa loop_closure(const Dfa& input, std::size_t max_states) {
    Dfa d = input.minimized();
    const auto n = static_cast<std::uint32_t>(d.state_count());
    if (d.empty() || n == 0) return d;  // a complete DFA has a state; the guard keeps % n defined
    // NFA state (q, phase, p) → (q * n + p) * 2 + phase. Phase 0 reads v from q towards acceptance;
    // an accepting p moves by ε to phase 1 at the start, which reads u and accepts at p = q.
    const auto code = [n](std::uint32_t q, std::uint32_t phase, std::uint32_t p) {
        return (q * n + p) * 2 + phase;
    };
    const auto close = [&](std::vector<std::uint32_t>& set) {
        const std::size_t size = set.size();
        for (std::size_t i = 0; i < size; ++i) {
            const std::uint32_t c = set[i];
            if (c % 2 == 0 && d.accepting((c / 2) % n)) set.push_back(code((c / 2) / n, 1, d.start()));
        }
        std::sort(set.begin(), set.end());
        set.erase(std::unique(set.begin(), set.end()), set.end());
    };
    std::vector<std::uint32_t> first;
    for (State q = 0; q < n; ++q)
        if (d.live(q)) first.push_back(code(q, 0, q));
    close(first);

    std::map<std::vector<std::uint32_t>, State> ids;
    std::vector<std::vector<std::uint32_t>> sets;
    std::vector<State> next;
    std::vector<bool> accepting;
    const auto intern = [&](std::vector<std::uint32_t> set) -> State {
        const auto found = ids.find(set);
        if (found != ids.end()) return found->second;
        if (sets.size() >= max_states)
            throw Error("loop closure needs more than " + std::to_string(max_states) + " states");
        const auto id = static_cast<State>(sets.size());
        bool accept = false;
        for (const std::uint32_t c : set)
            if (c % 2 == 1 && (c / 2) % n == (c / 2) / n) accept = true;
        ids.emplace(set, id);
        sets.push_back(std::move(set));
        accepting.push_back(accept);
        next.resize(sets.size() * kTokenCount);
        return id;
    };
    intern(std::move(first));
    for (std::size_t i = 0; i < sets.size(); ++i)
        for (int t = 0; t < kTokenCount; ++t) {
            std::vector<std::uint32_t> target;
            for (const std::uint32_t c : sets[i]) {
                const std::uint32_t q = (c / 2) / n;
                const State p = d.next((c / 2) % n, static_cast<Token>(t));
                if (d.live(p)) target.push_back(code(q, c % 2, p));
            }
            close(target);
            const State id = intern(std::move(target)); // may grow `sets` and `next`
            next[at(static_cast<State>(i), t)] = id;
        }
    return Dfa::from_table(std::move(next), std::move(accepting), 0).minimized();
}

// --- state elimination ----------------------------------------------------------------------------

namespace {

struct Node;
using Expr = std::shared_ptr<const Node>; // nullptr is ∅

enum class Kind { Eps, Sym, Alt, Cat, Star, Plus };

struct Node {
    Kind kind = Kind::Eps;
    std::vector<Expr> kids;
    std::string text; // printed form; also the identity used for simplification
    bool has_eps = false; // Alt: ε is one of kids
};

Expr make(Kind kind, std::vector<Expr> kids, std::string text, bool has_eps = false) {
    auto node = std::make_shared<Node>();
    node->kind = kind;
    node->kids = std::move(kids);
    node->text = std::move(text);
    node->has_eps = has_eps;
    return node;
}

const Expr& eps() {
    static const Expr e = make(Kind::Eps, {}, "ε");
    return e;
}

Expr sym(Token t) { return make(Kind::Sym, {}, token_name(t)); }

// An operand of a postfix operator.
std::string operand(const Expr& e) { return e->kind == Kind::Sym ? e->text : "(" + e->text + ")"; }

bool same(const Expr& a, const Expr& b) { return a->kind == b->kind && a->text == b->text; }

Expr mk_star(const Expr& x);

// The sequence Y stands for inside a concatenation.
std::vector<Expr> items(const Expr& y) { return y->kind == Kind::Cat ? y->kids : std::vector<Expr>{y}; }

Expr mk_alt(const std::vector<Expr>& members) {
    std::vector<Expr> flat;
    bool has_eps = false;
    const auto add = [&](const Expr& m) {
        if (m->kind == Kind::Eps) {
            has_eps = true;
            return;
        }
        for (const Expr& f : flat)
            if (same(f, m)) return;
        flat.push_back(m);
    };
    for (const Expr& m : members) {
        if (!m) continue;
        if (m->kind == Kind::Alt) {
            if (m->has_eps) has_eps = true;
            for (const Expr& k : m->kids)
                if (k->kind != Kind::Eps) add(k);
        } else {
            add(m);
        }
    }
    // X ⊆ X*, X+ ⊆ X*: drop them beside X*; ε beside a star is redundant; ε | X+ = X*.
    std::vector<Expr> kept;
    for (const Expr& m : flat) {
        bool covered = false;
        for (const Expr& s : flat)
            if (s->kind == Kind::Star && s != m &&
                (same(s->kids[0], m) || (m->kind == Kind::Plus && same(s->kids[0], m->kids[0]))))
                covered = true;
        if (!covered) kept.push_back(m);
    }
    if (has_eps) {
        for (Expr& m : kept)
            if (m->kind == Kind::Plus) {
                m = mk_star(m->kids[0]);
                has_eps = false;
            }
        for (const Expr& m : kept)
            if (m->kind == Kind::Star) has_eps = false;
    }
    if (kept.empty()) return has_eps ? eps() : nullptr;
    if (kept.size() == 1 && !has_eps) return kept[0];
    std::string text;
    for (std::size_t i = 0; i < kept.size(); ++i) text += (i ? "|" : "") + kept[i]->text;
    if (has_eps) text = (kept.size() == 1 ? operand(kept[0]) : "(" + text + ")") + "?";
    if (has_eps) kept.push_back(eps());
    return make(Kind::Alt, std::move(kept), std::move(text), has_eps);
}

Expr mk_plus(const Expr& y) {
    if (y->kind == Kind::Star || y->kind == Kind::Plus || y->kind == Kind::Eps) return mk_star(y);
    if (y->kind == Kind::Alt && y->has_eps) return mk_star(y);
    return make(Kind::Plus, {y}, operand(y) + "+");
}

Expr mk_star(const Expr& x) {
    if (!x || x->kind == Kind::Eps) return eps();
    if (x->kind == Kind::Star) return x;
    if (x->kind == Kind::Plus) return mk_star(x->kids[0]);
    if (x->kind == Kind::Alt && x->has_eps) {
        std::vector<Expr> rest;
        for (const Expr& k : x->kids)
            if (k->kind != Kind::Eps) rest.push_back(k);
        return mk_star(mk_alt(rest));
    }
    return make(Kind::Star, {x}, operand(x) + "*");
}

bool ends_with(const std::vector<Expr>& seq, std::size_t end, const std::vector<Expr>& tail) {
    if (end < tail.size()) return false;
    for (std::size_t i = 0; i < tail.size(); ++i)
        if (!same(seq[end - tail.size() + i], tail[i])) return false;
    return true;
}

Expr mk_cat(const std::vector<Expr>& parts) {
    std::vector<Expr> seq;
    const auto reduce = [&seq] {
        for (bool changed = true; changed;) {
            changed = false;
            const std::size_t n = seq.size();
            if (n < 2) return;
            const Expr& last = seq[n - 1];
            const Expr& prev = seq[n - 2];
            // Y* Y*, Y+ Y* → drop the star; Y* Y+ → Y+.
            if (last->kind == Kind::Star && (prev->kind == Kind::Star || prev->kind == Kind::Plus) &&
                same(last->kids[0], prev->kids[0])) {
                seq.pop_back();
                changed = true;
                continue;
            }
            if (last->kind == Kind::Plus && prev->kind == Kind::Star && same(last->kids[0], prev->kids[0])) {
                const Expr plus = last;
                seq.pop_back();
                seq.back() = plus;
                changed = true;
                continue;
            }
            // Y Y* → Y+ (Y possibly a sequence).
            if (last->kind == Kind::Star) {
                const std::vector<Expr> y = items(last->kids[0]);
                if (ends_with(seq, n - 1, y)) {
                    const Expr plus = mk_plus(last->kids[0]);
                    seq.resize(n - 1 - y.size());
                    seq.push_back(plus);
                    changed = true;
                    continue;
                }
            }
            // Y* Y → Y+.
            for (std::size_t m = 1; m < n; ++m) {
                const Expr& star = seq[n - 1 - m];
                if (star->kind != Kind::Star) continue;
                const std::vector<Expr> y = items(star->kids[0]);
                if (y.size() != m || !ends_with(seq, n, y)) continue;
                const Expr plus = mk_plus(star->kids[0]);
                seq.resize(n - 1 - m);
                seq.push_back(plus);
                changed = true;
                break;
            }
        }
    };
    for (const Expr& p : parts) {
        if (!p) return nullptr;
        if (p->kind == Kind::Eps) continue;
        for (const Expr& k : items(p)) {
            seq.push_back(k);
            reduce();
        }
    }
    if (seq.empty()) return eps();
    if (seq.size() == 1) return seq[0];
    std::string text;
    for (std::size_t i = 0; i < seq.size(); ++i) {
        const Expr& k = seq[i];
        if (i) text += ' ';
        text += (k->kind == Kind::Alt && !k->has_eps) ? "(" + k->text + ")" : k->text;
    }
    return make(Kind::Cat, std::move(seq), std::move(text));
}

} // namespace

std::optional<std::string> to_regex(const Dfa& input, std::size_t max_length) {
    const Dfa d = input.minimized();
    if (d.empty()) return std::string{};
    // Live states get GNFA ids 0..n-1; then the new start S and end E.
    std::vector<int> id(d.state_count(), -1);
    int n = 0;
    for (State s = 0; s < d.state_count(); ++s)
        if (d.live(s)) id[s] = n++;
    const int S = n, E = n + 1;
    std::vector<std::map<int, Expr>> out(static_cast<std::size_t>(n + 2));
    std::vector<std::set<int>> in(static_cast<std::size_t>(n + 2));
    const auto edge = [&](int p, int q) -> Expr& { return out[static_cast<std::size_t>(p)][q]; };
    const auto set_edge = [&](int p, int q, Expr e) {
        edge(p, q) = std::move(e);
        in[static_cast<std::size_t>(q)].insert(p);
    };
    for (State s = 0; s < d.state_count(); ++s) {
        if (id[s] < 0) continue;
        std::map<int, std::vector<Expr>> by_target;
        for (int t = 0; t < kTokenCount; ++t) {
            const State q = d.next(s, static_cast<Token>(t));
            if (id[q] >= 0) by_target[id[q]].push_back(sym(static_cast<Token>(t)));
        }
        for (auto& [q, syms] : by_target) set_edge(id[s], q, mk_alt(syms));
        if (d.accepting(s)) set_edge(id[s], E, eps());
    }
    set_edge(S, id[d.start()], eps());

    std::vector<bool> gone(static_cast<std::size_t>(n), false);
    for (int round = 0; round < n; ++round) {
        int best = -1;
        std::size_t best_cost = 0;
        for (int k = 0; k < n; ++k) {
            if (gone[static_cast<std::size_t>(k)]) continue;
            const auto& o = out[static_cast<std::size_t>(k)];
            const auto& i = in[static_cast<std::size_t>(k)];
            const std::size_t cost = (i.size() - i.count(k)) * (o.size() - o.count(k));
            if (best < 0 || cost < best_cost) {
                best = k;
                best_cost = cost;
            }
        }
        const int k = best;
        const auto ku = static_cast<std::size_t>(k);
        gone[ku] = true;
        const auto self = out[ku].find(k);
        const Expr loop = mk_star(self == out[ku].end() ? nullptr : self->second);
        const std::map<int, Expr> outs = out[ku];
        const std::set<int> ins = in[ku];
        for (const int p : ins) {
            if (p == k) continue;
            const Expr into = out[static_cast<std::size_t>(p)][k];
            for (const auto& [q, from] : outs) {
                if (q == k) continue;
                const Expr path = mk_cat({into, loop, from});
                const auto existing = out[static_cast<std::size_t>(p)].find(q);
                const Expr combined =
                    existing == out[static_cast<std::size_t>(p)].end() ? path : mk_alt({existing->second, path});
                if (combined && combined->text.size() > max_length) return std::nullopt;
                set_edge(p, q, combined);
            }
        }
        for (const int p : ins) out[static_cast<std::size_t>(p)].erase(k);
        for (const auto& [q, e] : outs) in[static_cast<std::size_t>(q)].erase(k);
        out[ku].clear();
        in[ku].clear();
    }
    const auto result = out[static_cast<std::size_t>(S)].find(E);
    if (result == out[static_cast<std::size_t>(S)].end() || !result->second) return std::string{};
    return result->second->text;
}

// --- library check --------------------------------------------------------------------------------

const char* to_string(Finding::Kind kind) noexcept {
    switch (kind) {
    case Finding::Intersect: return "intersect";
    case Finding::Subset: return "subset";
    case Finding::Equal: return "equal";
    case Finding::Prefix: return "prefix";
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
        f.kind = Finding::Prefix;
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
                    f.kind = Finding::Equal;
                } else if (x_in_y || y_in_x) {
                    f.kind = Finding::Subset;
                    if (y_in_x) std::swap(f.a, f.b);
                } else {
                    f.kind = Finding::Intersect;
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
        if (f.kind != Finding::Prefix) ++common;
    std::string out = std::to_string(findings.size()) + (findings.size() == 1 ? " overlap" : " overlaps") + " (" +
                      std::to_string(common) + " with common words, " + std::to_string(findings.size() - common) +
                      " prefix relations):\n";
    for (const Finding& f : findings) {
        const std::string a = "'" + f.a + "'";
        const std::string b = "'" + f.b + "'";
        switch (f.kind) {
        case Finding::Intersect:
            out += "intersect: " + a + " and " + b + " share words, e.g. " + words(f.witness) + "\n";
            out += "  common words: " + regex_text(f) + "\n";
            break;
        case Finding::Subset:
            out += "subset: every word of " + a + " is a word of " + b + ", e.g. " + words(f.witness) + "\n";
            out += "  words of " + a + ": " + regex_text(f) + "\n";
            break;
        case Finding::Equal:
            out += "equal: " + a + " and " + b + " accept the same words, e.g. " + words(f.witness) + "\n";
            out += "  words: " + regex_text(f) + "\n";
            break;
        case Finding::Prefix:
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
        if (f.kind == Finding::Prefix) item["continuation"] = names(f.continuation);
        item["intersection"] = f.regex_too_long ? ordered_json(nullptr) : ordered_json(f.intersection_regex);
        list.push_back(std::move(item));
    }
    ordered_json doc;
    doc["clean"] = findings.empty();
    doc["findings"] = std::move(list);
    return doc.dump(2) + "\n";
}

} // namespace smd::recognition
