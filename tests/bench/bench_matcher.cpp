// Throughput of the Matcher (thesis §4.2.3, Algorithm 1) on a long synthetic token stream with a
// 28-action library shaped like the thesis's Table 7.1: random words of the actions (random walks on
// their DFAs, so runs come from the patterns' + loops) separated by T_STILL runs. "Clean" is all
// exact matches; "Noisy" substitutes 2% of the tokens, sending stretches to approximate matching.
// Items are tokens, so items/s reads as tokens matched per second (a token stands for ≥ 6 samples).
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/pattern.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace smd::recognition;

constexpr std::size_t kTokens = 1 << 20;
constexpr std::size_t kSamplesPerToken = 6;

const smd::Library& bench_library() {
    static const smd::Library library = [] {
        const std::vector<std::pair<const char*, const char*>> patterns{
            {"Walk", "(T_Z T_X_Z T_N_X_Z)+"},
            {"Run", "(T_Z T_Y_Z T_N_Y_Z)+"},
            {"Jump", "(T_Y|T_Y_Z)+ (T_Z)+ (T_N_Y|T_N_Y_Z)+"},
            {"Side Walk Right", "(T_N_X)+"},
            {"Side Walk Left", "(T_X)+"},
            {"Idle", "(T_STILL)+"},
            {"Stomp", "((T_N_X)*)(T_Y)+(T_N_Y)+"},
            {"Punch", "((T_X_Z)*)(T_N_Z)+(T_Z)+(T_N_Z)+"},
            {"Kick", "(T_N_Z)+(T_Z)+((T_Y_Z)*)(T_Y T_Y_Z)+(T_N_Y T_Y)+"},
            {"Raise One Arm", "(T_X)+(T_N_X)+"},
            {"Raise Arms", "(T_Y)+(T_N_Y)+(T_Y)+(T_N_Y)+"},
            {"Get Angry", "(T_N_X)+(T_X)+(T_N_X)+"},
            {"Dismiss", "(T_Z)+(T_N_Z)+(T_Z)+(T_N_Z)+(T_Z)*"},
            {"Stop", "(T_N_Z)+(T_Z)+(T_Y)+(T_N_Y)+"},
            {"Greet", "(T_Y)+((T_N_X_Y)*)(T_N_X)+(T_X)+((T_X_N_Y)*)(T_N_Y)+"},
            {"Throw", "(T_Y)+(T_Z)+(T_N_Z)+((T_Y_N_Z)*)(T_N_Y)+"},
            {"Dance", "(T_Y)+(T_Z)+(T_N_Z)+(T_X)+(T_N_X)+(T_X)+((T_N_X_N_Z)*)(T_Y)+(T_N_Y)+"},
            {"Yell", "(T_Y)+(T_N_Y)+(T_Y)+(T_N_Y)+(T_Y)+(T_N_Y)+((T_Y_N_Z)*(T_N_Y_Z)*(T_N_Y)*)"},
            {"Back Flip", "(T_Y)+(T_Y_N_Z)+(T_N_Z)+((T_N_Y_N_Z)*)((T_N_Y)*)"},
            {"Kiss", "(T_N_Z)+(T_Z)+(T_N_Z)+(T_Z)+"},
            {"Block", "((T_Z)*)(T_N_X_Y)+((T_Y)*)(T_N_Y T_X_N_Y)+"},
            {"Duck", "(T_Y)+((T_N_X_Y)*)(T_N_X T_N_Y)+"},
            {"Cast Fireball", "((T_N_Y_N_Z)*)(T_N_Z)+(T_N_Y_Z T_Y)+"},
            {"Pick up", "(T_Y)+(T_Z T_N_Y)+(T_N_Y_Z T_Y)+"},
            {"Dodge", "(T_X_Y T_Y)+((T_N_X_N_Y)*(T_N_Y)*)(T_Y T_N_X_Y)+"},
            {"Uppercut Jab", "((T_Z)+)((T_Y_Z)+)((T_Y)+)((T_Y_N_Z)+)"},
            {"Spin", "(R_Y)+(R_N_Y)*"},
            {"Nod", "(R_X R_N_X)+"},
        };
        smd::Library out;
        for (const auto& [name, pattern] : patterns) {
            smd::ActionSpec spec;
            spec.name = name;
            spec.pattern = pattern;
            const std::string n = name;
            spec.cyclic = n == "Walk" || n == "Run" || n == "Side Walk Right" || n == "Side Walk Left" || n == "Idle" ||
                          n == "Nod";
            out.actions.push_back(spec);
        }
        return out;
    }();
    return library;
}

std::vector<TokenEvent> bench_stream(double noise) {
    const smd::Library& library = bench_library();
    std::vector<Dfa> dfas;
    for (const auto& a : library.actions)
        dfas.push_back(Pattern::compile(a.pattern, a.name).dfa());
    std::mt19937_64 rng(99);
    std::vector<Token> tokens;
    tokens.reserve(kTokens + 64);
    while (tokens.size() < kTokens) {
        tokens.insert(tokens.end(), 1 + rng() % 3, kStill);
        const std::size_t word_start = tokens.size();
        const Dfa& dfa = dfas[rng() % dfas.size()];
        Dfa::State q = dfa.start();
        for (std::size_t steps = 0; steps < 40; ++steps) {
            if (dfa.accepting(q) && rng() % 4 == 0) break;
            std::vector<Token> options;
            for (int t = 0; t < kTokenCount; ++t)
                if (dfa.live(dfa.next(q, static_cast<Token>(t)))) options.push_back(static_cast<Token>(t));
            const Token t = options[rng() % options.size()];
            tokens.push_back(t);
            q = dfa.next(q, t);
        }
        if (!dfa.accepting(q)) tokens.resize(word_start); // an unfinished word: drop it, the clean stream is all exact
    }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (Token& t : tokens)
        if (t != kStill && unit(rng) < noise) t = static_cast<Token>(rng() % (2 * kDirectionCount));
    std::vector<TokenEvent> events(tokens.size());
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        events[i].token = tokens[i];
        events[i].first = i * kSamplesPerToken;
        events[i].last = events[i].first + kSamplesPerToken - 1;
        events[i].t0 = static_cast<double>(events[i].first) / 90.0;
        events[i].t1 = static_cast<double>(events[i].last) / 90.0;
    }
    return events;
}

// Arg 0: the global parse (the default); 1: the thesis's longest match.
void run(benchmark::State& state, const std::vector<TokenEvent>& events) {
    MatcherParams params;
    params.mode = state.range(0) == 0 ? MatchMode::global : MatchMode::greedy;
    Matcher matcher(bench_library(), params);
    std::size_t approximate = 0;
    for (auto _ : state) {
        matcher.reset();
        approximate = 0;
        for (std::size_t i = 0; i < events.size(); ++i) {
            matcher.push(events[i]);
            if ((i & 4095) == 4095)
                for (const auto& s : matcher.take_segments())
                    approximate += s.segment.match != smd::MatchKind::exact ? 1 : 0;
        }
        matcher.finish();
        for (const auto& s : matcher.take_segments())
            approximate += s.segment.match != smd::MatchKind::exact ? 1 : 0;
        benchmark::DoNotOptimize(approximate);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * events.size()));
    state.counters["not_exact"] = static_cast<double>(approximate);
    state.counters["samples/s"] = benchmark::Counter(
        static_cast<double>(state.iterations() * events.size() * kSamplesPerToken), benchmark::Counter::kIsRate);
}

void BM_MatcherClean(benchmark::State& state) {
    static const std::vector<TokenEvent> events = bench_stream(0.0);
    run(state, events);
}
BENCHMARK(BM_MatcherClean)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_MatcherNoisy(benchmark::State& state) {
    static const std::vector<TokenEvent> events = bench_stream(0.02);
    run(state, events);
}
BENCHMARK(BM_MatcherNoisy)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

} // namespace
