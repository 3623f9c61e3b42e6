#pragma once
// Private: edit distance from a token word to a regular language (thesis §4.2.3, approximate
// matching), prepared once per action so the Matcher's gaps cost no set-up.

#include <smd/recognition/pattern.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace smd::recognition::detail {

// The live part of a DFA as successor lists (distinct live targets per state), which is what the
// Levenshtein dynamic programming walks: at most a few targets per state in action patterns, where
// the 53-column table is mostly the dead state.
class LevenshteinAutomaton {
public:
    explicit LevenshteinAutomaton(const Dfa& dfa);

    // Reusable buffers of distance(); one per thread.
    struct Scratch {
        std::vector<int> current;
        std::vector<int> next;
    };

    // min over words u of L(dfa) of lev(word, u), when ≤ max_distance (clamped to ≥ 0).
    std::optional<int> distance(std::span<const Token> word, int max_distance, Scratch& scratch) const;

private:
    // Insertions (pattern tokens absent from the word) inside one column, by increasing cost.
    void close_insertions(std::vector<int>& column, int max_distance) const;

    Dfa m_dfa;
    std::vector<std::uint32_t> m_begin; // CSR: successors of state q are m_targets[m_begin[q] .. m_begin[q+1])
    std::vector<Dfa::State> m_targets;
};

} // namespace smd::recognition::detail
