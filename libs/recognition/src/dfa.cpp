// Complete DFAs over the token alphabet (thesis §4.2.4): the subset construction from a Thompson
// program with a state budget (RE2's DFA budget, built eagerly here because the overlap checks need
// whole automata and action patterns are small), complement, reachable product automata for
// intersection and union, Hopcroft minimization (Hopcroft 1971, with the partition-refinement
// bookkeeping of Valmari & Lehtinen 2008), emptiness with a breadth-first shortest witness, inclusion,
// and the full-match and longest-prefix runs the Matcher builds on.
#include "dfa.hpp"

#include <smd/error.hpp>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace smd::recognition {

namespace {

constexpr std::size_t kAlphabet = kTokenCount;

std::uint64_t pair_key(Dfa::State a, Dfa::State b) { return (std::uint64_t{a} << 32) | b; }

} // namespace

Dfa::Dfa() : Dfa(std::vector<State>(kAlphabet, 0), std::vector<std::uint8_t>{0}, 0) {}

Dfa::Dfa(std::vector<State> transitions, std::vector<std::uint8_t> accepting, State start)
    : m_next(std::move(transitions)), m_accepting(std::move(accepting)), m_live(m_accepting.size(), 0), m_start(start) {
    // live = accepting or reaches an accepting state: backward breadth-first search over the
    // reversed transitions, kept as a compressed adjacency list.
    const std::size_t n = m_accepting.size();
    std::vector<std::uint32_t> offsets(n + 1, 0);
    for (const State target : m_next)
        ++offsets[target + 1];
    for (std::size_t s = 0; s < n; ++s)
        offsets[s + 1] += offsets[s];
    std::vector<State> sources(m_next.size());
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < m_next.size(); ++i)
        sources[fill[m_next[i]]++] = static_cast<State>(i / kAlphabet);
    std::vector<State> queue;
    for (std::size_t s = 0; s < n; ++s)
        if (m_accepting[s] != 0) {
            m_live[s] = 1;
            queue.push_back(static_cast<State>(s));
        }
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const State s = queue[head];
        for (std::uint32_t k = offsets[s]; k < offsets[s + 1]; ++k) {
            const State p = sources[k];
            if (m_live[p] == 0) {
                m_live[p] = 1;
                queue.push_back(p);
            }
        }
    }
}

Dfa Dfa::from_table(std::vector<State> transitions, std::vector<bool> accepting, State start) {
    const std::size_t n = accepting.size();
    if (n == 0) throw std::invalid_argument("Dfa::from_table: a DFA needs at least one state");
    if (transitions.size() != n * kAlphabet)
        throw std::invalid_argument("Dfa::from_table: the table needs state_count * kTokenCount entries");
    if (start >= n) throw std::invalid_argument("Dfa::from_table: start state out of range");
    for (const State target : transitions)
        if (target >= n) throw std::invalid_argument("Dfa::from_table: transition target out of range");
    std::vector<std::uint8_t> flags(n);
    for (std::size_t s = 0; s < n; ++s)
        flags[s] = accepting[s] ? 1 : 0;
    return Dfa(std::move(transitions), std::move(flags), start);
}

Dfa Dfa::complement() const {
    std::vector<std::uint8_t> flags(m_accepting.size());
    for (std::size_t s = 0; s < flags.size(); ++s)
        flags[s] = m_accepting[s] != 0 ? 0 : 1;
    return Dfa(m_next, std::move(flags), m_start);
}

namespace {

// The reachable part of the product of a and b, accepting where accept(a, b) holds.
template <class Accept>
std::pair<std::vector<Dfa::State>, std::vector<std::uint8_t>> product(const Dfa& a, const Dfa& b, Accept accept,
                                                                      std::size_t max_states) {
    std::vector<Dfa::State> table;
    std::vector<std::uint8_t> flags;
    std::vector<std::pair<Dfa::State, Dfa::State>> pairs;
    std::unordered_map<std::uint64_t, Dfa::State> ids;
    auto intern = [&](Dfa::State x, Dfa::State y) {
        const auto [it, inserted] = ids.try_emplace(pair_key(x, y), static_cast<Dfa::State>(pairs.size()));
        if (inserted) {
            if (pairs.size() >= max_states)
                throw Error("product automaton needs more than " + std::to_string(max_states) + " states");
            pairs.emplace_back(x, y);
            flags.push_back(accept(a.accepting(x), b.accepting(y)) ? 1 : 0);
        }
        return it->second;
    };
    intern(a.start(), b.start());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto [x, y] = pairs[i];
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            const auto token = static_cast<Token>(t);
            table.push_back(intern(a.next(x, token), b.next(y, token)));
        }
    }
    return {std::move(table), std::move(flags)};
}

} // namespace

Dfa Dfa::intersect(const Dfa& other, std::size_t max_states) const {
    auto [table, flags] = product(
        *this, other, [](bool x, bool y) { return x && y; }, max_states);
    return Dfa(std::move(table), std::move(flags), 0);
}

Dfa Dfa::unite(const Dfa& other, std::size_t max_states) const {
    auto [table, flags] = product(
        *this, other, [](bool x, bool y) { return x || y; }, max_states);
    return Dfa(std::move(table), std::move(flags), 0);
}

Dfa Dfa::minimized() const {
    // 1. Keep the reachable states.
    const std::size_t all = state_count();
    std::vector<State> reachable{m_start};
    std::vector<std::uint8_t> seen(all, 0);
    seen[m_start] = 1;
    for (std::size_t head = 0; head < reachable.size(); ++head)
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            const State target = next(reachable[head], static_cast<Token>(t));
            if (seen[target] == 0) {
                seen[target] = 1;
                reachable.push_back(target);
            }
        }
    const std::size_t n = reachable.size();
    std::vector<State> local(all, 0);
    for (std::size_t i = 0; i < n; ++i)
        local[reachable[i]] = static_cast<State>(i);

    // Reversed transitions per token: sources of (t, q) at rev[rev_offsets[t * n + q] ...].
    std::vector<std::uint32_t> rev_offsets(kAlphabet * n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t t = 0; t < kAlphabet; ++t)
            ++rev_offsets[t * n + local[next(reachable[i], static_cast<Token>(t))] + 1];
    for (std::size_t k = 0; k < kAlphabet * n; ++k)
        rev_offsets[k + 1] += rev_offsets[k];
    std::vector<State> rev(kAlphabet * n);
    {
        std::vector<std::uint32_t> fill(rev_offsets.begin(), rev_offsets.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t t = 0; t < kAlphabet; ++t)
                rev[fill[t * n + local[next(reachable[i], static_cast<Token>(t))]]++] = static_cast<State>(i);
    }

    // 2. Hopcroft's refinement. Blocks are ranges of `elements`; a block's marked states are moved to
    // its front while splitting.
    std::vector<State> elements(n);
    std::vector<std::uint32_t> position(n);
    std::vector<std::uint32_t> block_of(n);
    struct Block {
        std::uint32_t begin, end, marked;
        bool pending; // in the worklist
    };
    std::vector<Block> blocks;
    {
        std::uint32_t k = 0;
        for (int accepting_pass = 1; accepting_pass >= 0; --accepting_pass) {
            const std::uint32_t begin = k;
            for (std::size_t i = 0; i < n; ++i)
                if ((m_accepting[reachable[i]] != 0) == (accepting_pass == 1)) {
                    elements[k] = static_cast<State>(i);
                    position[i] = k;
                    block_of[i] = static_cast<std::uint32_t>(blocks.size());
                    ++k;
                }
            if (k > begin) blocks.push_back({begin, k, 0, true});
        }
    }
    std::vector<std::uint32_t> worklist;
    for (std::uint32_t b = 0; b < blocks.size(); ++b)
        worklist.push_back(b);
    std::vector<State> splitter;
    std::vector<std::uint32_t> touched;
    while (!worklist.empty()) {
        const std::uint32_t a = worklist.back();
        worklist.pop_back();
        blocks[a].pending = false;
        splitter.assign(elements.begin() + blocks[a].begin, elements.begin() + blocks[a].end);
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            touched.clear();
            for (const State q : splitter)
                for (std::uint32_t k = rev_offsets[t * n + q]; k < rev_offsets[t * n + q + 1]; ++k) {
                    const State p = rev[k];
                    Block& block = blocks[block_of[p]];
                    const std::uint32_t slot = block.begin + block.marked;
                    if (position[p] < slot) continue; // already marked
                    const State other = elements[slot];
                    std::swap(elements[slot], elements[position[p]]);
                    position[other] = position[p];
                    position[p] = slot;
                    if (block.marked++ == 0) touched.push_back(block_of[p]);
                }
            for (const std::uint32_t b : touched) {
                Block& block = blocks[b];
                if (block.marked == block.end - block.begin) {
                    block.marked = 0;
                    continue;
                }
                // Split off the marked front as a new block.
                const std::uint32_t split_at = block.begin + block.marked;
                const Block fresh{block.begin, split_at, 0, false};
                block.begin = split_at;
                block.marked = 0;
                const auto fresh_id = static_cast<std::uint32_t>(blocks.size());
                const bool old_pending = block.pending;
                const std::uint32_t old_size = block.end - block.begin;
                blocks.push_back(fresh);
                for (std::uint32_t k = fresh.begin; k < fresh.end; ++k)
                    block_of[elements[k]] = fresh_id;
                if (old_pending || fresh.end - fresh.begin <= old_size) {
                    blocks[fresh_id].pending = true;
                    worklist.push_back(fresh_id);
                } else {
                    blocks[b].pending = true;
                    worklist.push_back(b);
                }
            }
        }
    }

    // 3. The quotient, renumbered breadth-first from the start block so equal languages give equal
    // tables.
    const std::size_t classes = blocks.size();
    std::vector<State> number(classes, 0);
    std::vector<std::uint8_t> numbered(classes, 0);
    std::vector<std::uint32_t> order; // block ids in new-number order
    auto visit = [&](std::uint32_t block) {
        if (numbered[block] == 0) {
            numbered[block] = 1;
            number[block] = static_cast<State>(order.size());
            order.push_back(block);
        }
    };
    visit(block_of[0]); // local state 0 is the start
    std::vector<State> table;
    table.reserve(classes * kAlphabet);
    std::vector<std::uint8_t> flags;
    for (std::size_t i = 0; i < order.size(); ++i) {
        const State representative = reachable[elements[blocks[order[i]].begin]];
        flags.push_back(m_accepting[representative]);
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            const std::uint32_t target = block_of[local[next(representative, static_cast<Token>(t))]];
            visit(target);
            table.push_back(number[target]);
        }
    }
    return Dfa(std::move(table), std::move(flags), 0);
}

std::optional<std::vector<Token>> Dfa::shortest_word() const {
    // Breadth-first, tokens in id order: states leave the queue in the order of their shortest,
    // then smallest, words, so the first accepting one gives the answer.
    const std::size_t n = state_count();
    std::vector<State> parent(n, 0);
    std::vector<Token> via(n, 0);
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<State> queue{m_start};
    seen[m_start] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const State s = queue[head];
        if (accepting(s)) {
            std::vector<Token> word;
            for (State at = s; at != m_start; at = parent[at])
                word.push_back(via[at]);
            std::reverse(word.begin(), word.end());
            return word;
        }
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            const State target = next(s, static_cast<Token>(t));
            if (seen[target] == 0 && live(target)) {
                seen[target] = 1;
                parent[target] = s;
                via[target] = static_cast<Token>(t);
                queue.push_back(target);
            }
        }
    }
    return std::nullopt;
}

bool Dfa::subset_of(const Dfa& other) const {
    // Search the reachable pairs for one this accepts and other rejects; no table is built.
    std::unordered_set<std::uint64_t> seen;
    std::vector<std::pair<State, State>> stack{{m_start, other.m_start}};
    seen.insert(pair_key(m_start, other.m_start));
    while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        if (accepting(x) && !other.accepting(y)) return false;
        if (!live(x)) continue; // nothing below is accepted by this
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            const auto token = static_cast<Token>(t);
            const State nx = next(x, token);
            const State ny = other.next(y, token);
            if (seen.insert(pair_key(nx, ny)).second) stack.emplace_back(nx, ny);
        }
    }
    return true;
}

bool Dfa::equivalent(const Dfa& other) const { return subset_of(other) && other.subset_of(*this); }

bool Dfa::matches(std::span<const Token> tokens) const noexcept {
    State s = m_start;
    for (const Token token : tokens)
        s = next(s, token);
    return accepting(s);
}

std::optional<std::size_t> Dfa::longest_prefix_match(std::span<const Token> tokens) const noexcept {
    State s = m_start;
    std::optional<std::size_t> best;
    if (accepting(s)) best = 0;
    for (std::size_t i = 0; i < tokens.size() && live(s); ++i) {
        s = next(s, tokens[i]);
        if (accepting(s)) best = i + 1;
    }
    return best;
}

namespace detail {

namespace {

struct SubsetHash {
    std::size_t operator()(const std::vector<std::uint32_t>& subset) const noexcept {
        std::uint64_t h = 1469598103934665603ULL;
        for (const std::uint32_t x : subset)
            h = (h ^ x) * 1099511628211ULL;
        return static_cast<std::size_t>(h);
    }
};

} // namespace

Dfa determinize(const Nfa& nfa, std::size_t max_states, std::string_view action_name) {
    // A DFA state is the sorted set of Token and Match instructions of an ε-closure.
    std::vector<std::vector<std::uint32_t>> subsets;
    std::unordered_map<std::vector<std::uint32_t>, Dfa::State, SubsetHash> ids;
    std::vector<std::uint32_t> visited(nfa.insts.size(), 0);
    std::uint32_t mark = 0;
    auto intern = [&](std::vector<std::uint32_t> subset) {
        std::sort(subset.begin(), subset.end());
        const auto found = ids.find(subset);
        if (found != ids.end()) return found->second;
        if (subsets.size() >= max_states) {
            Location location;
            location.where = "action '" + std::string(action_name) + "'";
            throw Error(location, "pattern needs more than " + std::to_string(max_states) +
                                      " DFA states (PatternLimits::max_dfa_states)");
        }
        const auto id = static_cast<Dfa::State>(subsets.size());
        ids.emplace(subset, id);
        subsets.push_back(std::move(subset));
        return id;
    };
    {
        std::vector<std::uint32_t> closure;
        const std::uint32_t start[] = {nfa.start};
        epsilon_closure(nfa, start, visited, ++mark, closure);
        intern(std::move(closure));
    }
    std::vector<Dfa::State> table;
    std::vector<bool> accepting;
    std::array<std::vector<std::uint32_t>, kAlphabet> targets;
    for (std::size_t i = 0; i < subsets.size(); ++i) {
        for (auto& list : targets)
            list.clear();
        bool accepts = false;
        for (const std::uint32_t pc : subsets[i]) {
            const Inst& inst = nfa.insts[pc];
            if (inst.op == Inst::Op::match)
                accepts = true;
            else
                targets[inst.token].push_back(inst.out);
        }
        accepting.push_back(accepts);
        for (std::size_t t = 0; t < kAlphabet; ++t) {
            std::vector<std::uint32_t> closure;
            epsilon_closure(nfa, targets[t], visited, ++mark, closure);
            // intern may grow `subsets`; the loop re-reads it by index.
            table.push_back(intern(std::move(closure)));
        }
    }
    return Dfa::from_table(std::move(table), std::move(accepting), 0);
}

} // namespace detail

} // namespace smd::recognition
