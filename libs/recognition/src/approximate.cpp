// Approximate matching (thesis §4.2.3): the edit distance between a token word and an action's
// language. The thesis turns each expression into "Levenshtein expressions" (each `+` taken once,
// each `*` dropped, alternatives expanded) and compares the word with every expansion; that misses
// words the pattern accepts (two cycles of a `+`, an optional part present) and grows exponentially
// with alternatives. We compute the same quantity exactly instead, with the classical dynamic
// programming of a word against an automaton (Wagner 1974; the Levenshtein-automaton view of Schulz
// & Mihov 2002): D[i][q] = fewest edits reading word[0..i) and reaching DFA state q, with
// substitution/match along a transition, deletion of a word token in place, and insertion of a
// pattern token along a transition within a column. Work is O(|word| · transitions · max_distance)
// and stops as soon as a whole column exceeds max_distance.
#include "approximate.hpp"

#include <smd/recognition/matcher.hpp>

#include <algorithm>
#include <limits>

namespace smd::recognition {
namespace detail {

LevenshteinAutomaton::LevenshteinAutomaton(const Dfa& dfa) : m_dfa(dfa) {
    const std::size_t states = dfa.state_count();
    m_begin.assign(states + 1, 0);
    std::vector<Dfa::State> row;
    for (std::size_t q = 0; q < states; ++q) {
        m_begin[q] = static_cast<std::uint32_t>(m_targets.size());
        const auto state = static_cast<Dfa::State>(q);
        if (!dfa.live(state)) continue;
        row.clear();
        for (int token = 0; token < kTokenCount; ++token) {
            const Dfa::State target = dfa.next(state, static_cast<Token>(token));
            if (dfa.live(target)) row.push_back(target);
        }
        std::sort(row.begin(), row.end());
        row.erase(std::unique(row.begin(), row.end()), row.end());
        m_targets.insert(m_targets.end(), row.begin(), row.end());
    }
    m_begin[states] = static_cast<std::uint32_t>(m_targets.size());
}

void LevenshteinAutomaton::close_insertions(std::vector<int>& column, int max_distance) const {
    const std::size_t states = column.size();
    for (int cost = 0; cost < max_distance; ++cost) {
        for (std::size_t q = 0; q < states; ++q) {
            if (column[q] != cost) continue;
            for (std::uint32_t k = m_begin[q]; k < m_begin[q + 1]; ++k) {
                int& target = column[m_targets[k]];
                target = std::min(target, cost + 1);
            }
        }
    }
}

std::optional<int> LevenshteinAutomaton::distance(std::span<const Token> word, int max_distance,
                                                  Scratch& scratch) const {
    max_distance = std::max(max_distance, 0);
    const int unreachable = max_distance + 1;
    const std::size_t states = m_dfa.state_count();
    std::vector<int>& current = scratch.current;
    std::vector<int>& next = scratch.next;
    current.assign(states, unreachable);
    next.assign(states, unreachable);
    if (!m_dfa.live(m_dfa.start())) return std::nullopt;
    current[m_dfa.start()] = 0;
    close_insertions(current, max_distance);

    for (const Token token : word) {
        std::fill(next.begin(), next.end(), unreachable);
        bool reachable = false;
        for (std::size_t q = 0; q < states; ++q) {
            const int cost = current[q];
            if (cost > max_distance) continue;
            reachable = true;
            next[q] = std::min(next[q], cost + 1); // delete `token`
            const Dfa::State exact = m_dfa.next(static_cast<Dfa::State>(q), token);
            for (std::uint32_t k = m_begin[q]; k < m_begin[q + 1]; ++k) {
                const Dfa::State target = m_targets[k];
                next[target] = std::min(next[target], cost + (target == exact ? 0 : 1)); // match / substitute
            }
        }
        if (!reachable) return std::nullopt;
        close_insertions(next, max_distance);
        std::swap(current, next);
    }

    int best = unreachable;
    for (std::size_t q = 0; q < states; ++q)
        if (m_dfa.accepting(static_cast<Dfa::State>(q))) best = std::min(best, current[q]);
    if (best > max_distance) return std::nullopt;
    return best;
}

} // namespace detail

std::vector<Token> collapse_runs(std::span<const Token> tokens) {
    std::vector<Token> out;
    out.reserve(tokens.size());
    for (const Token token : tokens)
        if (out.empty() || out.back() != token) out.push_back(token);
    return out;
}

std::optional<int> language_edit_distance(const Dfa& dfa, std::span<const Token> word, int max_distance) {
    const detail::LevenshteinAutomaton automaton(dfa);
    detail::LevenshteinAutomaton::Scratch scratch;
    return automaton.distance(word, max_distance, scratch);
}

} // namespace smd::recognition
