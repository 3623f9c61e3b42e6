#pragma once
// Private: Thompson programs (RE2's Prog) for token patterns, and their direct simulation.

#include "ast.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace smd::recognition::detail {

struct Inst {
    enum class Op : std::uint8_t { token, split, match };
    Op op = Op::match;
    Token token = 0;        // Op::token: the token consumed
    std::uint32_t out = 0;  // Token: next; Split: first branch
    std::uint32_t out1 = 0; // Split: second branch
};

// A Thompson NFA: Token instructions consume one token, Split instructions are ε-moves to two
// places, Match accepts. Instruction 0 is the Match.
struct Nfa {
    std::vector<Inst> insts;
    std::uint32_t start = 0;
};

Nfa compile_nfa(const Node& node);

// The set of Token and Match instructions reachable by ε-moves from `from` (any order, no repeats).
// `visited` must have one entry per instruction; entries equal to `mark` count as visited, so a
// caller can reuse the buffer by bumping the mark.
void epsilon_closure(const Nfa& nfa, std::span<const std::uint32_t> from, std::vector<std::uint32_t>& visited,
                     std::uint32_t mark, std::vector<std::uint32_t>& out);

// Full match by simulating the state set (Thompson 1968), no DFA.
bool nfa_matches(const Nfa& nfa, std::span<const Token> tokens);

} // namespace smd::recognition::detail
