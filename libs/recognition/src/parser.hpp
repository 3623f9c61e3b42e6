#pragma once
// Private: the global parse of a track's token stream (matcher.hpp, MatchMode::global). The stream is
// read as runs (maximal repeats of one token) and parsed as the cheapest sequence of action segments
// under one cost (parse costs in matcher.hpp), by a Viterbi search over (run, action, automaton
// state) with decisions fixed once every surviving hypothesis agrees on them, or after a bounded lag.

#include <smd/library.hpp>
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/pattern.hpp>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace smd::recognition::detail {

// The run-collapsed language of `dfa`: the words w = t₁…tₙ such that some t₁^k₁ … tₙ^kₙ (every kᵢ ≥ 1)
// is in L(dfa). Minimal. Throws smd::Error past max_states subset states.
Dfa collapse_language(const Dfa& dfa, std::size_t max_states);

// The integer costs of the parse (milli-edits), derived once from ParseCosts.
struct CostTable {
    std::int32_t action = 0;
    std::int32_t unknown_segment = 0;
    std::int32_t deletion = 0;
    std::int32_t insertion = 0;
    std::int32_t unknown_run_cost = 0;
    std::int32_t corner_insertion = 0;
    std::int32_t kind_substitution = 0;
    double generality_per_bit = 0.0;
    std::int32_t max_deletions = 0;
    std::int32_t beam = 0;
    std::size_t max_lag_runs = 0;
    std::size_t max_hypotheses = 0;
    // substitution[a * kTokenCount + b]: replacing pattern token b by input token a; < 0 = not allowed.
    std::vector<std::int32_t> substitution;

    explicit CostTable(const ParseCosts& costs);
    // angle[a * kTokenCount + b]: between the axis-sign directions of two motion tokens (radians).
    std::vector<double> angle;

    // Cost of inserting a run of motion token t between runs of `previous` and `next` (kStill when
    // there is none).
    std::int32_t insert(Token t, Token previous, Token next) const noexcept;
};

class GlobalParser {
public:
    GlobalParser(const Library& library, const MatcherParams& params, const PatternLimits& limits);

    void push(const TokenEvent& event);
    void finish();
    void reset();
    std::vector<MatchedSegment> take_segments();
    std::size_t buffered_events() const noexcept;

private:
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
    static constexpr std::int32_t kInfinity = 0x3FFFFFFF;

    struct Action {
        std::string name;
        std::optional<std::size_t> library_index; // nullopt: the separator (stills, not emitted)
        std::uint32_t start = 0;                  // global state
        bool motion = false;                      // reads some motion token (takes edits)
        bool emitted = true;
        std::int32_t cost = 0;                    // of a segment: ParseCosts::action + generality
    };
    struct Closure {
        std::uint32_t state;
        std::int32_t cost;
    };
    struct Edge {
        Token token;
        std::uint32_t target;
    };
    struct Run {
        Token token = kStill;
        std::size_t first_event = 0; // absolute event index
        std::size_t events = 0;
        Token previous = kStill;     // token of the run before (kStill at the start)
    };
    struct Hyp {
        std::uint32_t state = 0;     // global DFA state, or kUnknownState
        std::int32_t cost = 0;
        std::int32_t start_cost = 0; // cost when the segment started (boundary + segment cost)
        std::size_t origin = 0;      // boundary the segment started after (absolute boundary index)
    };
    // The best way to have a segment end after run k (boundary k + 1; boundary 0 is the take's start).
    struct Boundary {
        std::int32_t cost = kInfinity;
        std::size_t previous = 0;    // boundary the ending segment started after
        std::uint32_t action = kNone;
        std::int32_t edits = 0;
    };

    void add_action(const Dfa& dfa, Action action);
    void process_run(std::size_t index, Token next_token);
    void relax(std::vector<Hyp>& column, std::uint32_t state, std::int32_t cost, std::int32_t start_cost,
               std::size_t origin);
    Boundary best_end() const;
    void commit(bool final);
    void emit_until(std::size_t boundary);
    const Boundary& boundary_at(std::size_t index) const { return m_boundaries[index - m_boundary_base]; }
    Boundary& boundary_at(std::size_t index) { return m_boundaries[index - m_boundary_base]; }
    const Run& run_at(std::size_t index) const { return m_runs[index - m_run_base]; }

    CostTable m_costs;
    std::vector<Action> m_actions;
    // Global automaton: state 0 is the shared dead state.
    std::vector<std::uint32_t> m_next;       // state * kTokenCount + token
    std::vector<std::uint32_t> m_action_of;  // per state
    std::vector<std::uint8_t> m_accepting;   // per state
    std::vector<std::int32_t> m_end_cost;    // deletions to acceptance; kInfinity = none
    std::vector<std::uint32_t> m_closure_begin;
    std::vector<Closure> m_closure;          // states reachable by deletions, the state itself first
    // Readings of motion token t in state g: m_read[m_read_begin[g * kTokenCount + t] ..], the
    // cheapest cost per target state (deletions + match or substitution).
    std::vector<std::uint32_t> m_read_begin;
    std::vector<Closure> m_read;
    // Reading motion token t as the first run of a new segment, over every action: the cheapest
    // cost per target state (deletions + match or substitution), without the segment's own cost.
    std::vector<std::uint32_t> m_start_begin;
    std::vector<Closure> m_start;
    std::vector<std::uint32_t> m_edge_begin;
    std::vector<Edge> m_edges;               // live motion successors
    std::uint32_t m_unknown_state = 0;       // pseudo-state of unknown segments

    // Stream.
    std::deque<TokenEvent> m_events;         // from m_event_base on
    std::size_t m_event_base = 0;
    std::deque<Run> m_runs;                  // from m_run_base on; the last may still grow
    std::size_t m_run_base = 0;
    std::deque<Boundary> m_boundaries;       // from m_boundary_base on
    std::size_t m_boundary_base = 0;
    std::size_t m_committed = 0;             // boundary up to which segments were emitted
    std::vector<Hyp> m_column;
    std::vector<Hyp> m_scratch;
    std::vector<std::uint32_t> m_slot;       // per state: index in the column being built, or kNone
    bool m_finished = false;
    std::vector<MatchedSegment> m_out;
};

} // namespace smd::recognition::detail
