#pragma once
// The Matcher (thesis §4.2.3): turns a track's token stream into action segments, by the global
// parse (MatchMode::global, the default) or the thesis's Algorithm 1 (MatchMode::greedy, whose rules
// are on Matcher below). Decisions: docs/decisions.md#423-action-matching
//
// The Matcher is a streaming state machine (DESIGN §6.3): push() one TokenEvent at a time,
// take_segments() whenever convenient, finish() at the end of the take; match() is the batch form and
// gives the same segments.

#include <smd/action_list.hpp>
#include <smd/library.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/token.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace smd::recognition {

namespace detail {
class GlobalParser;
}

// How a track's tokens are read.
//  - Global (default): the whole stream as the cheapest sequence of action segments (parse costs
//    below), by a Viterbi search with a bounded lag; see ParseCosts.
//  - Greedy: the thesis's Algorithm 1, longest exact match first, approximate matching of the gaps
//    (the rules documented on Matcher). Kept for comparison and for libraries tuned to it.
enum class MatchMode { global, greedy };

// The costs of the global parse, in edits (one edit = one unit-cost Levenshtein operation). A track's
// token stream is read as runs (maximal repeats of one token: a stroke); the parse chooses segments
// (an action, or unknown) covering every run, each action segment reading its runs through the
// action's run-collapsed language with these edits, and minimizes the total:
//   Σ segments (action or unknown_segment) + Σ edits + Σ unknown runs.
// Edits, each on one run:
//  - match: the run's token is the pattern's next token: 0.
//  - substitution of pattern token u by run token t, both translations or both rotations:
//    direction · (1 − cos θ(t, u)) with θ the angle between their axis-sign directions: 0.29 for 45°
//    neighbours (T_X ↔ T_X_Y), 0.42 for 54.7° (T_X ↔ T_X_Y_Z), 1 for 90°, 2 for opposites
//    (T_X ↔ T_N_X, as costly as deleting one and inserting the other); translation ↔ rotation costs
//    `kind`. The thesis asks for "a token distance which is more relevant of their spatial
//    representation" (§4.2.7); (1 − cos θ) is half the squared chord between the unit directions.
//  - insertion of a run the pattern does not have: `insertion`, or `corner` when its direction lies
//    between the runs before and after it (within 10° of the shorter arc joining them): the blend of
//    a rounded corner. (Weighing insertions by run length, so short runs cost less, scored the same
//    on the development doodles and let one-token actions vanish into their neighbours.)
//  - deletion of a pattern token absent from the input: `deletion`, at most max_deletions in a row.
// A segment's first run is read by the pattern (a match or a substitution, after deletions): a stray
// run between two segments is the earlier one's insertion, so every boundary has one place.
// T_STILL runs are never edited: only an action whose pattern reads T_STILL (the library's Idle)
// takes them, otherwise they separate segments, so a pause is a hard boundary. An unknown segment
// costs unknown_segment plus unknown_run per run: an action is read only where its edits cost less
// than calling the stretch unknown.
// Decisions are fixed as soon as every hypothesis still within `beam` of the best agrees on them (at
// every pause at the latest), and forced after max_lag_runs runs on the best hypothesis. With a beam
// wide enough and no forced decision the result is the exact optimum of the costs (the tests check
// it against a brute-force search with beam 1000); the default beam keeps the development doodles'
// readings for a tenth of the work. Batch and streaming results are the same by construction
// (match() is the streaming class fed everything).
struct ParseCosts {
    double action = 0.4;             // chosen on the development doodles: 0.15–0.5 score the same
    double unknown_segment = 1.5;
    double insertion = 1.0;
    double unknown_run = 0.5;
    double corner = 0.35;
    double deletion = 1.0;
    double direction = 1.0;
    double kind = 1.0;
    // Per bit of an action's generality: log2 of the number of words of up to 8 runs its
    // run-collapsed language holds. A segment that two actions read equally well goes to the more
    // specific one (a learned pattern full of unions and optional runs would otherwise swallow the
    // gestures of the actions it contains); small enough never to outweigh an edit.
    double generality = 0.005;
    int max_deletions = 3;
    double beam = 1.5;               // hypotheses costlier than the best by more are dropped
    std::size_t max_lag_runs = 256;  // bounds memory and latency on pause-free takes
    std::size_t max_hypotheses = 8192;

    // Throws smd::Error naming the first bad field.
    void validate() const;
};

struct MatcherParams {
    MatchMode mode = MatchMode::global;
    ParseCosts costs;
    // The rest is MatchMode::greedy's, except idle_action, which both modes use.
    // Largest edit distance (insertions, deletions, substitutions of tokens) of an approximate
    // match, the thesis's leven_threshold = 2. With 0 only run collapsing is forgiven ("T_Z T_Z T_X_Z"
    // for "T_Z T_X_Z"); a negative value disables approximate matching.
    int max_distance = 2;
    // A stretch longer than this many raw tokens without a T_STILL is cut here for approximate
    // matching, which bounds the memory and work of a gap (the exact path is not affected).
    std::size_t max_gap_tokens = 512;
    // Tokens a partial match may read past the last accepted end (or past the start when nothing
    // was accepted yet) before the Matcher decides as if every DFA had died there. Bounds the buffer
    // and the re-reading of pathological patterns ("(T_X)+ T_Y" over an endless T_X run); a cyclic
    // match that keeps accepting is never cut.
    std::size_t max_lookahead_tokens = 4096;
    // When the library has an action of this name, runs of T_STILL that no action matches exactly
    // become segments of it (the library's Idle is normally "(T_STILL)+" and matches them itself).
    std::string idle_action = "Idle";
};

// One recognized segment and the tokens it covers (in input order, not collapsed).
struct MatchedSegment {
    ActionSegment segment; // action ("unknown" for no match), samples, times, kind
    std::vector<Token> tokens;
    std::optional<std::size_t> action_index; // into Library::actions; nullopt for unknown
};
// Field by field, segment included (ActionSegment itself has no comparison).
bool operator==(const MatchedSegment& a, const MatchedSegment& b) noexcept;

// Name given to segments no action explains.
using smd::kUnknownAction;

// Rules, in order, from the current start token s:
//  1. Exact: the longest nonempty prefix from s accepted by some action's DFA; ties → library order.
//     (An action with "loop": true accepts every cyclic shift of its pattern, §4.5.)
//     Reading stops once no DFA is live (partial matches are tracked until then).
//  2. Cyclic extension (Algorithm 1, "last action is cyclic && partially matched → add read input to
//     action curve segment"): when the winner is cyclic and its DFA stayed live past the accepted end
//     (an unfinished last cycle), those tokens join its segment, unless an exact match starts right
//     after the accepted end (exact beats the extension).
//  3. T_STILL with no exact match: part of an `idle_action` segment when the library has that
//     action, otherwise a separator that is dropped.
//  4. Gap (no exact match, s not still): let r be the next T_STILL (or the end of the take, or
//     s + max_gap_tokens) and p the first position in (s, r) from which some action matches exactly
//     (p = r when none does). Two readings compete: (A) the whole stretch [s, r) is one action with
//     errors: its run-collapsed tokens are compared with every action by edit distance to the
//     action's language, the smallest distance ≤ max_distance winning (ties → library order),
//     provided it is smaller than the collapsed length (a lone stray token is never "approximately"
//     an action); (B) [s, p) is explained alone, the same way or else as `unknown`, and matching
//     resumes at p. B costs its distance, or its collapsed length when unknown; A is taken only when
//     strictly cheaper, so an exact match after a few stray tokens survives (exact beats
//     approximate) while an action with an error in the middle is still recognized as a whole.
class Matcher {
public:
    // Compiles every action's pattern once; a bad pattern throws its located smd::Error.
    explicit Matcher(const Library& library, MatcherParams params = {}, PatternLimits limits = {});
    ~Matcher();
    Matcher(Matcher&&) noexcept;
    Matcher& operator=(Matcher&&) noexcept;
    Matcher(const Matcher&) = delete;
    Matcher& operator=(const Matcher&) = delete;

    // Feeds the next token. Segments become available as soon as they are decided.
    void push(const TokenEvent& event);
    // End of the take: decides everything still buffered.
    void finish();
    // Back to the initial state (segments not taken are discarded); the library stays compiled.
    void reset();
    // The segments decided so far, in order, and forgets them.
    std::vector<MatchedSegment> take_segments();

    // Events held for undecided segments: bounded by the current segment (or gap) in steady state.
    std::size_t buffered_events() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    std::unique_ptr<detail::GlobalParser> m_parser; // MatchMode::global
};

// Batch form: a Matcher fed every event, then finished.
std::vector<MatchedSegment> match(const Library& library, std::span<const TokenEvent> events,
                                  const MatcherParams& params = {}, const PatternLimits& limits = {});

// Consecutive equal tokens merged into one ("T_X T_X T_Y" → "T_X T_Y").
std::vector<Token> collapse_runs(std::span<const Token> tokens);

// The smallest Levenshtein distance (unit-cost token insertions, deletions, substitutions) between
// `word` and any word of the DFA's language, when it is ≤ max_distance; nullopt otherwise. Exact
// dynamic programming over (position in word, DFA state), so `*`, `+` and `|` need no expansion.
std::optional<int> language_edit_distance(const Dfa& dfa, std::span<const Token> word, int max_distance);

} // namespace smd::recognition
