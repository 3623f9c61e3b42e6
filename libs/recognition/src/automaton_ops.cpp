// Operations on token automata (automaton_ops.hpp). §4.5's "loop" actions accept every cyclic shift
// of their pattern: the subset construction of an NFA that guesses the state q where the shifted
// word's second part starts (v from q to acceptance, then u from the start back to q). The overlap
// checks (overlap.cpp) compare languages without the empty word, and against the proper prefixes of
// another's words (every state with a live successor accepting). §4.2.4 reverts an automaton into a
// regular expression; here by state elimination (a generalized NFA whose edges carry expressions,
// eliminating the state with the fewest in × out edges first), which gives the thesis's T_Z* T_Y+ for
// T_Z* T_Y+ T_X* ∩ T_Z* T_Y+. Its expressions are the pattern parser's trees (ast.hpp), built and
// simplified by the term constructors there and printed by to_text.
#include "ast.hpp"

#include <smd/error.hpp>
#include <smd/recognition/automaton_ops.hpp>

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace smd::recognition {

namespace {

using State = Dfa::State;

std::size_t at(State s, int t) { return static_cast<std::size_t>(s) * kTokenCount + static_cast<std::size_t>(t); }

// The terms in a vector, each copied or moved in once (a braced list would copy them all again).
template <typename... Terms>
std::vector<detail::Term> terms(Terms&&... each) {
    std::vector<detail::Term> out;
    out.reserve(sizeof...(each));
    (out.emplace_back(std::forward<Terms>(each)), ...);
    return out;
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
        for (int t = 0; t < kTokenCount; ++t)
            next[at(s, t)] = dfa.next(s, static_cast<Token>(t));
    }
    const auto fresh = static_cast<State>(n);
    for (int t = 0; t < kTokenCount; ++t)
        next[at(fresh, t)] = dfa.next(dfa.start(), static_cast<Token>(t));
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
    if (d.empty() || n == 0) return d; // a complete DFA has a state; the guard keeps % n defined
    // NFA state (q, phase, p) → (q * n + p) * 2 + phase. Phase 0 reads v from q towards acceptance;
    // an accepting p moves by ε to phase 1 at the start, which reads u and accepts at p = q.
    const auto code = [n](std::uint32_t q, std::uint32_t phase, std::uint32_t p) { return (q * n + p) * 2 + phase; };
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

std::optional<std::string> to_regex(const Dfa& input, std::size_t max_length) {
    using detail::Node;
    using detail::Term;
    const Dfa d = input.minimized();
    if (d.empty()) return std::string{};
    // Live states get GNFA ids 0..n-1; then the new start S and end E. An edge without an expression
    // (nullopt) is ∅.
    std::vector<int> id(d.state_count(), -1);
    int n = 0;
    for (State s = 0; s < d.state_count(); ++s)
        if (d.live(s)) id[s] = n++;
    const int S = n, E = n + 1;
    std::vector<std::map<int, Term>> out(static_cast<std::size_t>(n + 2));
    std::vector<std::set<int>> in(static_cast<std::size_t>(n + 2));
    const auto set_edge = [&](int p, int q, Term e) {
        out[static_cast<std::size_t>(p)][q] = std::move(e);
        in[static_cast<std::size_t>(q)].insert(p);
    };
    for (State s = 0; s < d.state_count(); ++s) {
        if (id[s] < 0) continue;
        std::map<int, std::vector<Term>> by_target;
        for (int t = 0; t < kTokenCount; ++t) {
            const State q = d.next(s, static_cast<Token>(t));
            if (id[q] >= 0) by_target[id[q]].emplace_back(Node::literal(static_cast<Token>(t)));
        }
        for (auto& [q, tokens] : by_target)
            set_edge(id[s], q, detail::alternate_terms(std::move(tokens)));
        if (d.accepting(s)) set_edge(id[s], E, Node::epsilon());
    }
    set_edge(S, id[d.start()], Node::epsilon());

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
        // k leaves the graph with its edges, taken out here: below, only outs and ins stand for them.
        const std::map<int, Term> outs = std::exchange(out[ku], {});
        const std::set<int> ins = std::exchange(in[ku], {});
        const auto self = outs.find(k);
        const Node loop = detail::star_term(self == outs.end() ? Term{} : self->second);
        for (const int p : ins) {
            if (p == k) continue;
            const Term& into = out[static_cast<std::size_t>(p)][k];
            for (const auto& [q, from] : outs) {
                if (q == k) continue;
                Term path = detail::concat_terms(terms(into, loop, from));
                const auto existing = out[static_cast<std::size_t>(p)].find(q);
                if (existing != out[static_cast<std::size_t>(p)].end())
                    path = detail::alternate_terms(terms(std::move(existing->second), std::move(path)));
                if (path && detail::to_text(*path).size() > max_length) return std::nullopt;
                set_edge(p, q, std::move(path));
            }
        }
        for (const int p : ins)
            out[static_cast<std::size_t>(p)].erase(k);
        for (const auto& [q, e] : outs)
            in[static_cast<std::size_t>(q)].erase(k);
    }
    const auto result = out[static_cast<std::size_t>(S)].find(E);
    if (result == out[static_cast<std::size_t>(S)].end() || !result->second) return std::string{};
    return detail::to_text(*result->second);
}

} // namespace smd::recognition
