// The Matcher of thesis §4.2.3 (Algorithm 1): a streaming maximal-munch lexer over motion tokens
// with every action of the library run in parallel, the cyclic-action extension of Algorithm 1,
// T_STILL runs as Idle, and approximate matching (approximate.cpp) for stretches no action matches
// exactly. The rules are listed on the class in matcher.hpp. Actions with "loop": true are matched
// through the union of their pattern's cyclic shifts (§4.5, automaton_ops.cpp's loop_closure).
// Decisions: docs/decisions.md#423-action-matching; looping actions:
// docs/decisions.md#425-learning-action-expression
//
// Hot path: all actions' minimal DFAs are copied into one flat transition table whose state 0 is
// the (shared) dead state, and only the actions still live are stepped, so a token costs one table
// lookup per live action, with no allocation (the event buffer grows to the longest segment once)
// and no exception. A first-token dispatch table starts only the actions that survive the first
// token of a segment. Events are buffered from the current start while some DFA is live, as any
// maximal-munch lexer must; after a match the tokens read past its end are read again.
#include "approximate.hpp"
#include "parser.hpp"

#include <smd/error.hpp>
#include <smd/recognition/automaton_ops.hpp>
#include <smd/recognition/matcher.hpp>

#include <algorithm>
#include <limits>
#include <utility>

namespace smd::recognition {

namespace {

constexpr std::uint32_t kDead = 0;

// The §4.5 closure of a "loop": true action, its state budget being the pattern's; a blow-up names
// the action like a pattern error does.
Dfa loop_closure_of(const Dfa& dfa, const std::string& action, const PatternLimits& limits) {
    try {
        return loop_closure(dfa, limits.max_dfa_states);
    } catch (const Error& e) {
        throw Error(Location{{}, {}, {}, "action '" + action + "'"}, e.message());
    }
}

struct CompiledAction {
    std::string name;
    std::size_t library_index = 0;
    bool cyclic = false;
    bool approximate = true; // the synthetic Idle fallback takes part in exact matching only
    std::uint32_t start = kDead;
};

// Pending cyclic segment (rule 2): accepted up to accepted_end, live up to live_end.
struct Pending {
    std::uint32_t action = 0;
    std::size_t first = 0;
    std::size_t accepted_end = 0;
    std::size_t live_end = 0;
};

} // namespace

struct Matcher::Impl {
    MatcherParams params;
    std::vector<CompiledAction> actions;
    std::vector<detail::LevenshteinAutomaton> levenshtein; // per action with approximate = true
    std::vector<std::uint32_t> next;                       // global state * kTokenCount + token
    std::vector<std::uint8_t> accepting;                   // per global state
    // First-token dispatch: for token t, entries [dispatch_begin[t], dispatch_begin[t + 1]) of
    // dispatch_action / dispatch_state, in library order.
    std::vector<std::uint32_t> dispatch_begin;
    std::vector<std::uint32_t> dispatch_action;
    std::vector<std::uint32_t> dispatch_state;

    // Stream state.
    std::vector<TokenEvent> events; // events[head..] undecided (and pending->first.. when pending)
    std::size_t head = 0;           // current start s
    std::size_t scan = 0;           // next event to feed the DFAs
    bool fresh = true;              // nothing fed since the start
    std::size_t live_count = 0;
    std::vector<std::uint32_t> live_action; // library order
    std::vector<std::uint32_t> live_state;
    std::vector<std::size_t> last_live; // per action: 1 + last position where it was live
    std::size_t best_end = 0;           // > head when some action accepted
    std::uint32_t best_action = 0;
    bool in_gap = false;
    std::size_t gap_scan = 0;
    std::optional<Pending> pending;
    std::vector<MatchedSegment> out;
    // Scratch of gaps.
    std::vector<Token> collapsed;
    detail::LevenshteinAutomaton::Scratch dp_scratch;

    Impl(const Library& library, MatcherParams matcher_params, const PatternLimits& limits);

    void add_action(const Dfa& dfa, CompiledAction action);
    void build_dispatch();

    void feed(std::size_t pos) noexcept;
    void pump(bool final);
    void restart(std::size_t pos);
    void on_exact();
    void on_no_exact();
    bool resolve_gap(bool final);

    bool exact_from(std::size_t pos, std::size_t end) const noexcept;
    // Best (distance, action) for events [s, e) collapsed, distance < collapsed length.
    std::optional<std::pair<int, std::uint32_t>> approximate(std::size_t s, std::size_t e);
    void emit(std::optional<std::uint32_t> action, std::size_t s, std::size_t e, MatchKind kind, int distance);
    void clear_stream();
};

Matcher::Impl::Impl(const Library& library, MatcherParams matcher_params, const PatternLimits& limits)
    : params(std::move(matcher_params)) {
    next.assign(kTokenCount, kDead); // the shared dead state 0
    accepting.assign(1, 0);
    std::optional<std::size_t> idle_index;
    std::optional<Dfa> idle_dfa;
    for (std::size_t i = 0; i < library.actions.size(); ++i) {
        const ActionSpec& spec = library.actions[i];
        const Pattern pattern = Pattern::compile(spec.pattern, spec.name, limits);
        // §4.5: a looping action (a circle) may start at any of its cyclic shifts.
        const Dfa dfa = spec.loop ? loop_closure_of(pattern.dfa(), spec.name, limits) : pattern.dfa();
        CompiledAction action;
        action.name = spec.name;
        action.library_index = i;
        action.cyclic = spec.cyclic;
        add_action(dfa, std::move(action));
        levenshtein.emplace_back(dfa);
        if (!idle_index && spec.name == params.idle_action) {
            idle_index = i;
            idle_dfa = dfa;
        }
    }
    // Rule 3: still runs the library's Idle does not match itself become Idle, after every action.
    if (idle_index) {
        const Pattern stills = Pattern::compile("(T_STILL)+", params.idle_action, limits);
        if (!stills.dfa().subset_of(*idle_dfa)) {
            CompiledAction action;
            action.name = params.idle_action;
            action.library_index = *idle_index;
            action.cyclic = true;
            action.approximate = false;
            add_action(stills.dfa(), std::move(action));
        }
    }
    build_dispatch();
    live_action.resize(actions.size());
    live_state.resize(actions.size());
    last_live.assign(actions.size(), 0);
}

void Matcher::Impl::add_action(const Dfa& dfa, CompiledAction action) {
    const std::size_t offset = accepting.size();
    const std::size_t states = dfa.state_count();
    std::vector<std::uint32_t> global(states, kDead);
    std::size_t used = 0;
    for (std::size_t q = 0; q < states; ++q)
        if (dfa.live(static_cast<Dfa::State>(q))) global[q] = static_cast<std::uint32_t>(offset + used++);
    next.resize((offset + used) * kTokenCount, kDead);
    accepting.resize(offset + used, 0);
    for (std::size_t q = 0; q < states; ++q) {
        const std::uint32_t g = global[q];
        if (g == kDead) continue;
        accepting[g] = dfa.accepting(static_cast<Dfa::State>(q)) ? 1 : 0;
        for (int token = 0; token < kTokenCount; ++token)
            next[static_cast<std::size_t>(g) * kTokenCount + static_cast<std::size_t>(token)] =
                global[dfa.next(static_cast<Dfa::State>(q), static_cast<Token>(token))];
    }
    action.start = global[dfa.start()];
    actions.push_back(std::move(action));
}

void Matcher::Impl::build_dispatch() {
    dispatch_begin.assign(kTokenCount + 1, 0);
    for (int token = 0; token < kTokenCount; ++token) {
        dispatch_begin[static_cast<std::size_t>(token)] = static_cast<std::uint32_t>(dispatch_action.size());
        for (std::size_t a = 0; a < actions.size(); ++a) {
            const std::uint32_t state =
                next[static_cast<std::size_t>(actions[a].start) * kTokenCount + static_cast<std::size_t>(token)];
            if (state != kDead) {
                dispatch_action.push_back(static_cast<std::uint32_t>(a));
                dispatch_state.push_back(state);
            }
        }
    }
    dispatch_begin[kTokenCount] = static_cast<std::uint32_t>(dispatch_action.size());
}

// One token into every live DFA; records the longest accepted end (earliest action on ties, since
// the live list is in library order and only a strictly longer end replaces the best).
void Matcher::Impl::feed(std::size_t pos) noexcept {
    const Token token = events[pos].token;
    const std::size_t end = pos + 1;
    std::size_t kept = 0;
    // A live (action, state) pair survives this token; in place, since kept never passes the read index.
    const auto keep = [&](std::uint32_t action, std::uint32_t state) {
        live_action[kept] = action;
        live_state[kept] = state;
        ++kept;
        last_live[action] = end;
        if (accepting[state] && end > best_end) {
            best_end = end;
            best_action = action;
        }
    };
    if (fresh) {
        fresh = false;
        const std::uint32_t b = dispatch_begin[token];
        const std::uint32_t e = dispatch_begin[static_cast<std::size_t>(token) + 1];
        for (std::uint32_t k = b; k < e; ++k) keep(dispatch_action[k], dispatch_state[k]);
    } else {
        const std::uint32_t* table = next.data();
        for (std::size_t i = 0; i < live_count; ++i) {
            const std::uint32_t state = table[static_cast<std::size_t>(live_state[i]) * kTokenCount + token];
            if (state != kDead) keep(live_action[i], state);
        }
    }
    live_count = kept;
}

void Matcher::Impl::restart(std::size_t pos) {
    head = pos;
    scan = pos;
    fresh = true;
    live_count = 0;
    best_end = pos;
    // Drop decided events once they are the larger part of the buffer (amortized O(1) per event).
    const std::size_t keep_from = pending ? pending->first : head;
    if (keep_from >= 1024 && keep_from * 2 >= events.size()) {
        events.erase(events.begin(), events.begin() + static_cast<std::ptrdiff_t>(keep_from));
        head -= keep_from;
        scan -= keep_from;
        best_end -= keep_from;
        if (pending) {
            pending->first -= keep_from;
            pending->accepted_end -= keep_from;
            pending->live_end -= keep_from;
        }
    }
}

void Matcher::Impl::emit(std::optional<std::uint32_t> action, std::size_t s, std::size_t e, MatchKind kind,
                         int distance) {
    MatchedSegment m;
    m.segment.action = action ? actions[*action].name : std::string(kUnknownAction);
    m.segment.first = events[s].first;
    m.segment.last = events[e - 1].last;
    m.segment.t0 = events[s].t0;
    m.segment.t1 = events[e - 1].t1;
    m.segment.match = kind;
    m.segment.distance = distance;
    m.tokens.reserve(e - s);
    for (std::size_t i = s; i < e; ++i)
        m.tokens.push_back(events[i].token);
    if (action) m.action_index = actions[*action].library_index;
    out.push_back(std::move(m));
}

void Matcher::Impl::on_exact() {
    const std::size_t s = head;
    const std::size_t e = best_end;
    const std::uint32_t action = best_action;
    if (pending) { // an exact match right after the accepted end: the cycle's tail is not its own
        emit(pending->action, pending->first, pending->accepted_end, MatchKind::exact, 0);
        pending.reset();
    }
    if (actions[action].cyclic && last_live[action] > e)
        pending = Pending{action, s, e, last_live[action]};
    else
        emit(action, s, e, MatchKind::exact, 0);
    restart(e);
}

void Matcher::Impl::on_no_exact() {
    const std::size_t s = head;
    if (pending) { // Algorithm 1: a partially matched cyclic action keeps the tokens it read
        const Pending p = *pending;
        pending.reset();
        emit(p.action, p.first, p.live_end, MatchKind::exact, 0);
        restart(p.live_end);
        return;
    }
    if (events[s].token == kStill) { // no Idle in the library: a separator
        restart(s + 1);
        return;
    }
    in_gap = true;
    gap_scan = s;
}

bool Matcher::Impl::exact_from(std::size_t pos, std::size_t end) const noexcept {
    const Token first = events[pos].token;
    for (std::uint32_t k = dispatch_begin[first]; k < dispatch_begin[static_cast<std::size_t>(first) + 1]; ++k) {
        std::uint32_t state = dispatch_state[k];
        for (std::size_t i = pos + 1;; ++i) {
            if (accepting[state]) return true;
            if (i == end) break;
            state = next[static_cast<std::size_t>(state) * kTokenCount + events[i].token];
            if (state == kDead) break;
        }
    }
    return false;
}

std::optional<std::pair<int, std::uint32_t>> Matcher::Impl::approximate(std::size_t s, std::size_t e) {
    if (params.max_distance < 0) return std::nullopt;
    collapsed.clear();
    for (std::size_t i = s; i < e; ++i)
        if (collapsed.empty() || collapsed.back() != events[i].token) collapsed.push_back(events[i].token);
    // Strictly below the collapsed length, and strictly below the best so far (ties → library order).
    int bound = std::min(params.max_distance, static_cast<int>(collapsed.size()) - 1);
    std::optional<std::pair<int, std::uint32_t>> best;
    for (std::size_t a = 0; a < actions.size() && bound >= 0; ++a) {
        if (!actions[a].approximate) continue;
        const std::optional<int> d = levenshtein[a].distance(collapsed, bound, dp_scratch);
        if (d) {
            best = std::pair{*d, static_cast<std::uint32_t>(a)};
            bound = *d - 1;
        }
    }
    return best;
}

// Rule 4. Returns false while the stretch's end is not known yet.
bool Matcher::Impl::resolve_gap(bool final) {
    const std::size_t s = head;
    const std::size_t limit = s + std::max<std::size_t>(params.max_gap_tokens, 1);
    while (gap_scan < events.size() && gap_scan < limit && events[gap_scan].token != kStill)
        ++gap_scan;
    const bool known = gap_scan == limit || (gap_scan < events.size()) || final;
    if (!known) return false;
    const std::size_t r = gap_scan;
    in_gap = false;

    std::size_t p = s + 1;
    while (p < r && !exact_from(p, r))
        ++p;
    const std::optional<std::pair<int, std::uint32_t>> part = approximate(s, p);
    const int part_cost = part ? part->first : static_cast<int>(collapsed.size());
    if (p < r) {
        if (const auto whole = approximate(s, r); whole && whole->first < part_cost) {
            emit(whole->second, s, r, MatchKind::approximate, whole->first);
            restart(r);
            return true;
        }
    }
    if (part)
        emit(part->second, s, p, MatchKind::approximate, part->first);
    else
        emit(std::nullopt, s, p, MatchKind::unknown, 0);
    restart(p);
    return true;
}

void Matcher::Impl::pump(bool final) {
    for (;;) {
        if (in_gap) {
            if (!resolve_gap(final)) return;
            continue;
        }
        const std::size_t lookahead = std::max<std::size_t>(params.max_lookahead_tokens, 1);
        while (scan < events.size() && (fresh || (live_count > 0 && scan - best_end < lookahead)))
            feed(scan++);
        if (head == events.size())
            return; // nothing undecided (a pending segment always has tokens after its accepted end)
        if (live_count > 0 && !final && scan - best_end < lookahead) return; // some action may still read further
        if (best_end > head)
            on_exact();
        else
            on_no_exact();
    }
}

void Matcher::Impl::clear_stream() {
    events.clear();
    head = scan = 0;
    fresh = true;
    live_count = 0;
    best_end = 0;
    best_action = 0;
    in_gap = false;
    gap_scan = 0;
    pending.reset();
    out.clear();
}

Matcher::Matcher(const Library& library, MatcherParams params, PatternLimits limits) {
    if (params.mode == MatchMode::global)
        m_parser = std::make_unique<detail::GlobalParser>(library, params, limits);
    else
        m_impl = std::make_unique<Impl>(library, std::move(params), limits);
}
Matcher::~Matcher() = default;
Matcher::Matcher(Matcher&&) noexcept = default;
Matcher& Matcher::operator=(Matcher&&) noexcept = default;

void Matcher::push(const TokenEvent& event) {
    if (m_parser) return m_parser->push(event);
    m_impl->events.push_back(event);
    m_impl->pump(false);
}

void Matcher::finish() {
    if (m_parser) return m_parser->finish();
    m_impl->pump(true);
}

void Matcher::reset() {
    if (m_parser) return m_parser->reset();
    m_impl->clear_stream();
}

std::vector<MatchedSegment> Matcher::take_segments() {
    if (m_parser) return m_parser->take_segments();
    std::vector<MatchedSegment> taken;
    taken.swap(m_impl->out);
    return taken;
}

std::size_t Matcher::buffered_events() const noexcept {
    if (m_parser) return m_parser->buffered_events();
    const Impl& impl = *m_impl;
    const std::size_t keep_from = impl.pending ? impl.pending->first : impl.head;
    return impl.events.size() - keep_from;
}

bool operator==(const MatchedSegment& a, const MatchedSegment& b) noexcept {
    const ActionSegment& x = a.segment;
    const ActionSegment& y = b.segment;
    return x.action == y.action && x.first == y.first && x.last == y.last && x.t0 == y.t0 && x.t1 == y.t1 &&
           x.match == y.match && x.distance == y.distance && x.effort == y.effort && a.tokens == b.tokens &&
           a.action_index == b.action_index;
}

std::vector<MatchedSegment> match(const Library& library, std::span<const TokenEvent> events,
                                  const MatcherParams& params, const PatternLimits& limits) {
    Matcher matcher(library, params, limits);
    for (const TokenEvent& event : events)
        matcher.push(event);
    matcher.finish();
    return matcher.take_segments();
}

} // namespace smd::recognition
