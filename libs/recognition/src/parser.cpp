// The global parse of a token stream (MatchMode::global; costs documented on ParseCosts). Decisions:
// docs/decisions.md#423-action-matching. The actions' run-collapsed automata are joined into one
// global automaton whose states carry their deletion closures (the states a few skipped pattern
// tokens away) and their live motion successors (the substitution candidates).
//
// A hypothesis is (state, cost, the boundary its segment started after). Boundaries (the best way to
// end a segment after each run) form a tree through their `previous` links; the decisions are the
// common ancestor of every live hypothesis' origin, which the search reaches at every pause (only
// stills-reading actions survive a T_STILL run) and usually a few runs after an action's end.
#include "parser.hpp"

#include <smd/error.hpp>
#include <smd/recognition/automaton_ops.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

namespace smd::recognition {

void ParseCosts::validate() const {
    const auto check = [](double value, const char* name, double low, double high) {
        if (!(std::isfinite(value) && value >= low && value <= high))
            throw Error(Location{{}, {}, {}, std::string("parse cost '") + name + "'"},
                        std::to_string(value) + " is not in [" + std::to_string(low) + ", " +
                            std::to_string(high) + "]");
    };
    check(action, "action", 0.0, 100.0);
    check(unknown_segment, "unknown_segment", 0.0, 100.0);
    check(insertion, "insertion", 0.0, 100.0);
    check(unknown_run, "unknown_run", 0.0, 100.0);
    check(corner, "corner", 0.0, 100.0);
    check(deletion, "deletion", 0.01, 100.0);
    check(direction, "direction", 0.0, 100.0);
    check(kind, "kind", 0.0, 100.0);
    check(generality, "generality", 0.0, 1.0);
    check(beam, "beam", 0.0, 1000.0);
    check(static_cast<double>(max_deletions), "max_deletions", 0.0, 64.0);
    check(static_cast<double>(max_lag_runs), "max_lag_runs", 1.0, 1e9);
    check(static_cast<double>(max_hypotheses), "max_hypotheses", 1.0, 1e9);
}

namespace detail {
namespace {

constexpr std::uint32_t kDead = 0;

std::int32_t milli(double edits) { return static_cast<std::int32_t>(std::lround(edits * 1000.0)); }

bool is_motion(Token t) { return t != kStill; }

// Unit direction of a token's axis signs.
std::array<double, 3> direction_of(Token t) {
    const std::array<int, 3> s = signs_of(t);
    const double n = std::sqrt(static_cast<double>(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]));
    return {s[0] / n, s[1] / n, s[2] / n};
}

double angle_between(Token a, Token b) {
    const auto u = direction_of(a);
    const auto v = direction_of(b);
    const double c = std::clamp(u[0] * v[0] + u[1] * v[1] + u[2] * v[2], -1.0, 1.0);
    return std::acos(c);
}

std::size_t at(std::uint32_t state, Token t) {
    return static_cast<std::size_t>(state) * kTokenCount + static_cast<std::size_t>(t);
}

} // namespace

Dfa collapse_language(const Dfa& dfa, std::size_t max_states) {
    // R_t(q): the states reached from q by t^k, k ≥ 1.
    const std::size_t n = dfa.state_count();
    std::vector<std::vector<Dfa::State>> reach(n * kTokenCount);
    for (Dfa::State q = 0; q < n; ++q)
        for (int t = 0; t < kTokenCount; ++t) {
            std::vector<Dfa::State>& r = reach[at(q, static_cast<Token>(t))];
            Dfa::State s = dfa.next(q, static_cast<Token>(t));
            while (std::find(r.begin(), r.end(), s) == r.end()) {
                r.push_back(s);
                s = dfa.next(s, static_cast<Token>(t));
            }
            std::sort(r.begin(), r.end());
        }
    std::map<std::vector<Dfa::State>, Dfa::State> ids;
    std::vector<std::vector<Dfa::State>> sets;
    std::vector<Dfa::State> table;
    std::vector<bool> accepting;
    const auto id_of = [&](std::vector<Dfa::State> set) {
        const auto found = ids.find(set);
        if (found != ids.end()) return found->second;
        if (sets.size() >= max_states)
            throw Error(Location{}, "the run-collapsed automaton exceeds " + std::to_string(max_states) + " states");
        const auto id = static_cast<Dfa::State>(sets.size());
        ids.emplace(set, id);
        bool accept = false;
        for (Dfa::State q : set) accept = accept || dfa.accepting(q);
        accepting.push_back(accept);
        sets.push_back(std::move(set));
        return id;
    };
    id_of({dfa.start()});
    for (std::size_t i = 0; i < sets.size(); ++i) {
        table.resize(sets.size() * kTokenCount);
        for (int t = 0; t < kTokenCount; ++t) {
            std::vector<Dfa::State> target;
            for (Dfa::State q : sets[i]) {
                const auto& r = reach[at(q, static_cast<Token>(t))];
                target.insert(target.end(), r.begin(), r.end());
            }
            std::sort(target.begin(), target.end());
            target.erase(std::unique(target.begin(), target.end()), target.end());
            const Dfa::State id = id_of(std::move(target));
            table.resize(sets.size() * kTokenCount);
            table[i * kTokenCount + static_cast<std::size_t>(t)] = id;
        }
    }
    table.resize(sets.size() * kTokenCount);
    return Dfa::from_table(std::move(table), std::move(accepting), 0).minimized();
}

CostTable::CostTable(const ParseCosts& c)
    : action(milli(c.action)), unknown_segment(milli(c.unknown_segment)), deletion(milli(c.deletion)),
      insertion(milli(c.insertion)), unknown_run_cost(milli(c.unknown_run)), corner_insertion(milli(c.corner)), kind_substitution(milli(c.kind)), generality_per_bit(c.generality),
      max_deletions(c.max_deletions), beam(milli(c.beam)),
      max_lag_runs(c.max_lag_runs), max_hypotheses(c.max_hypotheses) {
    c.validate();
    substitution.assign(static_cast<std::size_t>(kTokenCount) * kTokenCount, -1);
    angle.assign(static_cast<std::size_t>(kTokenCount) * kTokenCount, 0.0);
    for (int a = 0; a < kTokenCount; ++a)
        for (int b = 0; b < kTokenCount; ++b) {
            const auto ta = static_cast<Token>(a);
            const auto tb = static_cast<Token>(b);
            if (!is_motion(ta) || !is_motion(tb)) continue;
            const std::size_t k = static_cast<std::size_t>(a) * kTokenCount + static_cast<std::size_t>(b);
            angle[k] = angle_between(ta, tb);
            if (a == b) continue;
            substitution[k] =
                kind_of(ta) == kind_of(tb) ? milli(c.direction * (1.0 - std::cos(angle[k]))) : kind_substitution;
        }
}

std::int32_t CostTable::insert(Token t, Token previous, Token next) const noexcept {
    if (!is_motion(previous) || !is_motion(next) || previous == next || kind_of(previous) != kind_of(t) ||
        kind_of(next) != kind_of(t))
        return insertion;
    constexpr double kSlack = 10.0 * std::numbers::pi / 180.0;
    const auto between = [&](Token a, Token b) {
        return angle[static_cast<std::size_t>(a) * kTokenCount + static_cast<std::size_t>(b)];
    };
    const bool corner = between(previous, t) + between(t, next) <= between(previous, next) + kSlack;
    return corner ? std::min(insertion, corner_insertion) : insertion;
}

GlobalParser::GlobalParser(const Library& library, const MatcherParams& params, const PatternLimits& limits)
    : m_costs(params.costs) {
    m_next.assign(kTokenCount, kDead);
    m_action_of.assign(1, kNone);
    std::optional<std::size_t> idle_index;
    std::optional<Dfa> idle_dfa;
    for (std::size_t i = 0; i < library.actions.size(); ++i) {
        const ActionSpec& spec = library.actions[i];
        const Pattern pattern = Pattern::compile(spec.pattern, spec.name, limits);
        Dfa dfa = pattern.dfa();
        try {
            if (spec.loop) dfa = loop_closure(dfa, limits.max_dfa_states);
            dfa = collapse_language(dfa, limits.max_dfa_states);
        } catch (const Error& e) {
            throw Error(Location{{}, {}, {}, "action '" + spec.name + "'"}, e.message());
        }
        if (!idle_index && spec.name == params.idle_action) {
            idle_index = i;
            idle_dfa = dfa;
        }
        add_action(dfa, Action{spec.name, i, 0, false, true});
    }
    // Still runs the library's Idle does not read become Idle; with no Idle they separate segments.
    const Dfa stills = collapse_language(Pattern::compile("(T_STILL)+", params.idle_action, limits).dfa(), 16);
    if (!idle_index)
        add_action(stills, Action{"", std::nullopt, 0, false, false});
    else if (!stills.subset_of(*idle_dfa))
        add_action(stills, Action{params.idle_action, idle_index, 0, false, true});

    m_unknown_state = static_cast<std::uint32_t>(m_action_of.size());
    m_next.resize(m_next.size() + kTokenCount, kDead);
    m_action_of.push_back(kNone);
    const std::size_t states = m_action_of.size();

    // Live motion successors and deletion closures (breadth first: every deletion costs the same).
    m_edge_begin.assign(states + 1, 0);
    for (std::uint32_t g = 0; g < states; ++g) {
        m_edge_begin[g] = static_cast<std::uint32_t>(m_edges.size());
        if (g == kDead || g == m_unknown_state) continue;
        for (int t = 0; t < kTokenCount; ++t) {
            const auto token = static_cast<Token>(t);
            const std::uint32_t target = m_next[at(g, token)];
            if (is_motion(token) && target != kDead) m_edges.push_back(Edge{token, target});
        }
    }
    m_edge_begin[states] = static_cast<std::uint32_t>(m_edges.size());
    m_end_cost.assign(states, kInfinity);
    m_closure_begin.assign(states + 1, 0);
    std::vector<std::int32_t> depth(states, -1);
    for (std::uint32_t g = 0; g < states; ++g) {
        m_closure_begin[g] = static_cast<std::uint32_t>(m_closure.size());
        if (g == kDead || g == m_unknown_state) continue;
        const std::size_t begin = m_closure.size();
        m_closure.push_back(Closure{g, 0});
        depth[g] = 0;
        for (std::size_t k = begin; k < m_closure.size(); ++k) {
            const Closure here = m_closure[k];
            const std::int32_t d = depth[here.state];
            if (d >= m_costs.max_deletions) continue;
            for (std::uint32_t e = m_edge_begin[here.state]; e < m_edge_begin[here.state + 1]; ++e) {
                const std::uint32_t target = m_edges[e].target;
                if (depth[target] >= 0) continue;
                depth[target] = d + 1;
                m_closure.push_back(Closure{target, (d + 1) * m_costs.deletion});
            }
        }
        for (std::size_t k = begin; k < m_closure.size(); ++k) {
            depth[m_closure[k].state] = -1;
            if (m_accepting[m_closure[k].state]) m_end_cost[g] = std::min(m_end_cost[g], m_closure[k].cost);
        }
    }
    m_closure_begin[states] = static_cast<std::uint32_t>(m_closure.size());
    m_slot.assign(states, kNone);

    // Every reading of a motion run in every state (deletions, then a match or a substitution),
    // tabulated once with the cheapest cost per target state: the hot loop walks one list per
    // hypothesis. A new segment's first run does not depend on what came before, so its readings by
    // every action are one more list per token.
    std::vector<std::uint32_t> motion_starts;  // of the actions that read motion
    for (const Action& a : m_actions)
        if (a.motion) motion_starts.push_back(a.start);
    std::vector<std::int32_t> best(states, kInfinity);
    std::vector<std::uint32_t> touched;
    const std::int32_t reading_bound = std::max(m_costs.insertion, m_costs.corner_insertion) + m_costs.beam;
    const auto offer_readings = [&](std::uint32_t g, Token token) {
        for (std::uint32_t k = m_closure_begin[g]; k < m_closure_begin[g + 1]; ++k) {
            const Closure c = m_closure[k];
            const auto offer = [&](std::uint32_t target, std::int32_t cost) {
                // A reading dearer than an insertion plus the beam can never survive (a hypothesis
                // is at least the previous best, and the column's best at most that plus an
                // insertion): leaving it out bounds the tables, whatever the library.
                if (cost > reading_bound) return;
                if (best[target] == kInfinity) touched.push_back(target);
                best[target] = std::min(best[target], cost);
            };
            const std::uint32_t matched = m_next[at(c.state, token)];
            if (matched != kDead) offer(matched, c.cost);
            for (std::uint32_t e = m_edge_begin[c.state]; e < m_edge_begin[c.state + 1]; ++e) {
                const Edge edge = m_edges[e];
                if (edge.token == token) continue;
                const std::int32_t sub =
                    m_costs.substitution[static_cast<std::size_t>(token) * kTokenCount + edge.token];
                if (sub >= 0) offer(edge.target, c.cost + sub);
            }
        }
    };
    // Cheapest first (state breaking ties): the hot loop stops at the first reading past its bound.
    const auto flush = [&](std::vector<Closure>& into) {
        const std::size_t from = into.size();
        for (const std::uint32_t target : touched) {
            into.push_back(Closure{target, best[target]});
            best[target] = kInfinity;
        }
        std::sort(into.begin() + static_cast<std::ptrdiff_t>(from), into.end(), [](const Closure& x, const Closure& y) {
            return x.cost != y.cost ? x.cost < y.cost : x.state < y.state;
        });
        touched.clear();
    };
    m_read_begin.assign(states * kTokenCount + 1, 0);
    for (std::uint32_t g = 0; g < states; ++g)
        for (int t = 0; t < kTokenCount; ++t) {
            m_read_begin[at(g, static_cast<Token>(t))] = static_cast<std::uint32_t>(m_read.size());
            if (g == kDead || g == m_unknown_state || !is_motion(static_cast<Token>(t))) continue;
            offer_readings(g, static_cast<Token>(t));
            flush(m_read);
        }
    m_read_begin[states * kTokenCount] = static_cast<std::uint32_t>(m_read.size());
    m_start_begin.assign(kTokenCount + 1, 0);
    for (int t = 0; t < kTokenCount; ++t) {
        m_start_begin[static_cast<std::size_t>(t)] = static_cast<std::uint32_t>(m_start.size());
        if (!is_motion(static_cast<Token>(t))) continue;
        for (const std::uint32_t start : motion_starts) offer_readings(start, static_cast<Token>(t));
        for (const std::uint32_t target : touched) best[target] += m_actions[m_action_of[target]].cost;
        flush(m_start);
    }
    m_start_begin[kTokenCount] = static_cast<std::uint32_t>(m_start.size());
    reset();
}

void GlobalParser::add_action(const Dfa& dfa, Action action) {
    const std::size_t offset = m_action_of.size();
    const std::size_t count = dfa.state_count();
    std::vector<std::uint32_t> global(count, kDead);
    std::size_t used = 0;
    for (std::size_t q = 0; q < count; ++q)
        if (dfa.live(static_cast<Dfa::State>(q))) global[q] = static_cast<std::uint32_t>(offset + used++);
    const auto index = static_cast<std::uint32_t>(m_actions.size());
    m_next.resize((offset + used) * kTokenCount, kDead);
    m_action_of.resize(offset + used, index);
    m_accepting.resize(offset + used, 0);
    for (std::size_t q = 0; q < count; ++q) {
        const std::uint32_t g = global[q];
        if (g == kDead) continue;
        m_accepting[g] = dfa.accepting(static_cast<Dfa::State>(q)) ? 1 : 0;
        for (int t = 0; t < kTokenCount; ++t) {
            const std::uint32_t target = global[dfa.next(static_cast<Dfa::State>(q), static_cast<Token>(t))];
            m_next[at(g, static_cast<Token>(t))] = target;
            if (target != kDead && is_motion(static_cast<Token>(t))) action.motion = true;
        }
    }
    action.start = global[dfa.start()];
    // Generality: the words of up to 8 runs the language accepts (counted in doubles: they can be
    // astronomically many), in bits.
    std::vector<double> paths(count, 0.0), next(count, 0.0);
    paths[dfa.start()] = 1.0;
    double words = 0.0;
    for (int length = 1; length <= 8; ++length) {
        std::fill(next.begin(), next.end(), 0.0);
        for (std::size_t q = 0; q < count; ++q) {
            if (paths[q] == 0.0) continue;
            for (int t = 0; t < kTokenCount; ++t) {
                const Dfa::State to = dfa.next(static_cast<Dfa::State>(q), static_cast<Token>(t));
                if (dfa.live(to)) next[to] += paths[q];
            }
        }
        paths.swap(next);
        for (std::size_t q = 0; q < count; ++q)
            if (dfa.accepting(static_cast<Dfa::State>(q))) words += paths[q];
    }
    action.cost = (action.motion ? m_costs.action : 0) + milli(m_costs.generality_per_bit * std::log2(1.0 + words));
    m_actions.push_back(std::move(action));
}

void GlobalParser::reset() {
    m_events.clear();
    m_event_base = 0;
    m_runs.clear();
    m_run_base = 0;
    m_boundaries.clear();
    m_boundaries.push_back(Boundary{0, 0, kNone, 0});
    m_boundary_base = 0;
    m_committed = 0;
    m_column.clear();
    m_finished = false;
    m_out.clear();
}

void GlobalParser::push(const TokenEvent& event) {
    if (m_finished) return;
    const std::size_t index = m_event_base + m_events.size();
    m_events.push_back(event);
    if (!m_runs.empty() && m_runs.back().token == event.token) {
        ++m_runs.back().events;
        return;
    }
    // The newest run is never decided before a later one starts, so only the take's first run has
    // no run before it.
    const Token previous = m_runs.empty() ? kStill : m_runs.back().token;
    m_runs.push_back(Run{event.token, index, 1, previous});
    // The run before the new one is complete, and its successor's token is known.
    const std::size_t count = m_run_base + m_runs.size();
    if (count >= 2) {
        process_run(count - 2, event.token);
        commit(false);
    }
}

void GlobalParser::finish() {
    if (m_finished) return;
    // Boundary k follows run k − 1: the runs folded into the lattice so far.
    const std::size_t processed = m_boundary_base + m_boundaries.size() - 1;
    const std::size_t count = m_run_base + m_runs.size();
    if (count > processed) process_run(count - 1, kStill);
    m_finished = true;
    commit(true);
}

void GlobalParser::relax(std::vector<Hyp>& column, std::uint32_t state, std::int32_t cost, std::int32_t start_cost,
                         std::size_t origin) {
    std::uint32_t& slot = m_slot[state];
    if (slot == kNone) {
        slot = static_cast<std::uint32_t>(column.size());
        column.push_back(Hyp{state, cost, start_cost, origin});
    } else if (cost < column[slot].cost) {
        column[slot] = Hyp{state, cost, start_cost, origin};
    }
}

void GlobalParser::process_run(std::size_t index, Token next_token) {
    const Run& run = run_at(index);
    const Token t = run.token;
    std::vector<Hyp>& column = m_scratch;
    column.clear();
    const Boundary& from = boundary_at(index);

    if (is_motion(t)) {
        const std::int32_t insert = m_costs.insert(t, run.previous, next_token);
        const std::int32_t unknown = m_costs.unknown_run_cost;
        // The column's best is at most the previous best plus this insertion: readings costlier than
        // that plus the beam would be dropped below anyway.
        std::int32_t previous_best = from.cost;
        for (const Hyp& h : m_column) previous_best = std::min(previous_best, h.cost);
        const std::int64_t limit = static_cast<std::int64_t>(previous_best) + insert + m_costs.beam;
        for (const Hyp& h : m_column) {
            if (h.state == m_unknown_state) {
                relax(column, m_unknown_state, h.cost + unknown, h.start_cost, h.origin);
                continue;
            }
            if (!m_actions[m_action_of[h.state]].motion) continue;
            relax(column, h.state, h.cost + insert, h.start_cost, h.origin);
            const std::size_t k = at(h.state, t);
            for (std::uint32_t r = m_read_begin[k]; r < m_read_begin[k + 1]; ++r) {
                const std::int32_t cost = h.cost + m_read[r].cost;
                if (cost > limit) break;
                relax(column, m_read[r].state, cost, h.start_cost, h.origin);
            }
        }
        if (from.cost < kInfinity) {
            // The start readings include their action's segment cost (sorted with it).
            for (std::uint32_t k = m_start_begin[t]; k < m_start_begin[static_cast<std::size_t>(t) + 1]; ++k) {
                const Closure s = m_start[k];
                if (from.cost + s.cost > limit) break;
                relax(column, s.state, from.cost + s.cost, from.cost + m_actions[m_action_of[s.state]].cost, index);
            }
            const std::int32_t u = from.cost + m_costs.unknown_segment;
            relax(column, m_unknown_state, u + unknown, u, index);
        }
    } else {
        // Stills are read exactly, by the actions whose patterns read them.
        for (const Hyp& h : m_column) {
            if (h.state == m_unknown_state) continue;
            const std::uint32_t next = m_next[at(h.state, t)];
            if (next != kDead) relax(column, next, h.cost, h.start_cost, h.origin);
        }
        if (from.cost < kInfinity)
            for (const Action& a : m_actions) {
                const std::uint32_t next = m_next[at(a.start, t)];
                if (next == kDead) continue;
                relax(column, next, from.cost + a.cost, from.cost + a.cost, index);
            }
    }
    for (const Hyp& h : column) m_slot[h.state] = kNone;

    // Beam, then the hypothesis budget (cheapest first, state id breaking ties).
    std::int32_t best = kInfinity;
    for (const Hyp& h : column) best = std::min(best, h.cost);
    const std::int64_t keep = static_cast<std::int64_t>(best) + m_costs.beam;
    std::erase_if(column, [&](const Hyp& h) { return h.cost > keep; });
    if (column.size() > m_costs.max_hypotheses) {
        std::sort(column.begin(), column.end(), [](const Hyp& a, const Hyp& b) {
            return a.cost != b.cost ? a.cost < b.cost : a.state < b.state;
        });
        column.resize(m_costs.max_hypotheses);
    }
    m_column.swap(column);

    m_boundaries.push_back(best_end());
}

// The cheapest segment end after the newest run, over the live hypotheses.
GlobalParser::Boundary GlobalParser::best_end() const {
    Boundary end;
    for (const Hyp& h : m_column) {
        const std::int32_t e = h.state == m_unknown_state ? 0 : m_end_cost[h.state];
        if (e >= kInfinity) continue;
        const std::int32_t total = h.cost + e;
        if (total < end.cost) {
            end.cost = total;
            end.previous = h.origin;
            end.action = h.state == m_unknown_state ? kNone : m_action_of[h.state];
            end.edits = total - h.start_cost;
        }
    }
    if (end.cost >= kInfinity && !m_column.empty()) {
        // No hypothesis can end here (none is within max_deletions of acceptance): the cheapest one
        // ends as unknown, so a take is never left unparsed.
        const Hyp* cheapest = &m_column.front();
        for (const Hyp& h : m_column)
            if (h.cost < cheapest->cost) cheapest = &h;
        end.cost = cheapest->cost + m_costs.unknown_segment;
        end.previous = cheapest->origin;
        end.action = kNone;
    }
    return end;
}

void GlobalParser::commit(bool final) {
    const std::size_t last = m_boundary_base + m_boundaries.size() - 1;  // the newest boundary
    if (final) {
        // The best complete parse ends at the last boundary.
        if (boundary_at(last).cost < kInfinity) emit_until(last);
        m_column.clear();
        return;
    }
    // The common ancestor of every live origin and of the newest boundary.
    const auto parent = [&](std::size_t b) { return boundary_at(b).previous; };
    std::optional<std::size_t> found;
    if (boundary_at(last).cost < kInfinity) found = last;
    for (const Hyp& h : m_column) {
        std::size_t a = h.origin;
        std::size_t b = found.value_or(a);
        while (a != b) {
            if (a > b)
                a = parent(a);
            else
                b = parent(b);
        }
        found = a;
    }
    if (!found) return;
    std::size_t common = *found;
    if (last - common > m_costs.max_lag_runs) {
        // Forced: follow the best hypothesis; the others must share its origin.
        const Hyp* best = nullptr;
        for (const Hyp& h : m_column)
            if (best == nullptr || h.cost < best->cost) best = &h;
        if (best != nullptr && best->origin > common) {
            const std::size_t keep = best->origin;
            const auto descends = [&](std::size_t b) {
                while (b > keep) b = parent(b);
                return b == keep;
            };
            std::erase_if(m_column, [&](const Hyp& h) { return !descends(h.origin); });
            if (!descends(last)) boundary_at(last) = best_end();
            common = keep;
        }
    }
    if (common > m_committed) emit_until(common);
}

void GlobalParser::emit_until(std::size_t boundary) {
    std::vector<std::size_t> chain;
    for (std::size_t b = boundary; b > m_committed; b = boundary_at(b).previous) chain.push_back(b);
    std::size_t from = m_committed;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const std::size_t to = *it;
        const Boundary& end = boundary_at(to);
        const Run& first_run = run_at(from);
        const Run& last_run = run_at(to - 1);
        const std::size_t e0 = first_run.first_event;
        const std::size_t e1 = last_run.first_event + last_run.events;  // exclusive
        const bool unknown = end.action == kNone;
        const Action* action = unknown ? nullptr : &m_actions[end.action];
        if (unknown || action->emitted) {
            MatchedSegment m;
            const TokenEvent& a = m_events[e0 - m_event_base];
            const TokenEvent& b = m_events[e1 - 1 - m_event_base];
            m.segment.action = unknown ? std::string(kUnknownAction) : action->name;
            m.segment.first = a.first;
            m.segment.last = b.last;
            m.segment.t0 = a.t0;
            m.segment.t1 = b.t1;
            if (unknown) {
                m.segment.match = MatchKind::unknown;
            } else {
                const std::int32_t edits = end.edits;  // the segment's own cost is in its start cost
                m.segment.match = edits > 0 ? MatchKind::approximate : MatchKind::exact;
                m.segment.distance = edits > 0 ? static_cast<double>(edits) / 1000.0 : 0.0;
                m.action_index = action->library_index;
            }
            m.tokens.reserve(e1 - e0);
            for (std::size_t e = e0; e < e1; ++e) m.tokens.push_back(m_events[e - m_event_base].token);
            m_out.push_back(std::move(m));
        }
        from = to;
    }
    m_committed = boundary;
    // Forget what is decided: runs, events and boundaries before the committed boundary.
    while (m_run_base < boundary) {
        m_runs.pop_front();
        ++m_run_base;
    }
    const std::size_t first_event = m_runs.empty() ? m_event_base + m_events.size() : m_runs.front().first_event;
    while (m_event_base < first_event) {
        m_events.pop_front();
        ++m_event_base;
    }
    while (m_boundary_base < boundary) {
        m_boundaries.pop_front();
        ++m_boundary_base;
    }
}

std::vector<MatchedSegment> GlobalParser::take_segments() {
    std::vector<MatchedSegment> out;
    out.swap(m_out);
    return out;
}

std::size_t GlobalParser::buffered_events() const noexcept { return m_events.size(); }

} // namespace detail

} // namespace smd::recognition
