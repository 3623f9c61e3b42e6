// Learning action expressions (thesis §4.2.5): run compression, the Backward Jump worked example at
// token level, a property test (every training sequence, compressed or run-expanded, matches the
// learned pattern), the DTW mean doodle, learning from synthesized human doodles, and bad input.
#include <smd/error.hpp>
#include <smd/recognition/learn.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/synth.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <random>
#include <string>
#include <vector>

using namespace smd::recognition;

namespace {

std::vector<Token> tokens_of(const smd::Track& track, double rate) {
    std::vector<Token> out;
    for (const TokenEvent& e : segment(track, rate)) out.push_back(e.token);
    return out;
}

} // namespace

TEST_CASE("learn: runs longer than two are compressed to two", "[learn]") {
    CHECK(format_tokens(compress_runs(parse_tokens("T_Y T_Y T_Y T_Y T_Z T_Y T_Z T_Z T_Z"))) ==
          "T_Y T_Y T_Z T_Y T_Z T_Z");
    CHECK(compress_runs(std::vector<Token>{}).empty());
    CHECK(format_tokens(compress_runs(parse_tokens("T_X T_X T_X"), 1)) == "T_X");
}

// The four sequences of §4.2.5 (three examples and the mean). Reading: a run of 2 is one mandatory
// token, a single token is optional. M = [T_Y, T_Y_N_Z, T_N_Y] for the first two sequences,
// [T_Y_N_Z, T_N_Z, T_N_Y] for the third and [T_Y, T_Y_N_Z, T_N_Z, T_N_Y] for the fourth, so r_3 is
// starred, as the thesis says ("the last T_N_Y T_N_Y of the fourth expression has been translated to
// (T_N_Y)*"). The printed boxes "T_N_Z T_N_Y_N_Z" (two different tokens in one box) and the lone boxed
// T_N_Y_N_Z are garbled: the printed result treats those tokens as optional, as this reading does.
// The printed result is garbled too (unbalanced parentheses, r_0 and r_1 fused into one group); derived
// from the algorithm it reads, slot by slot:
//   õ0 = T_Y_N_Z* T_Y*                         (third sequence only; printed "((T_Y_N_Z)*(T_Y)*)")
//   r0 = (T_Y|T_Y_N_Z)+    r1 = (T_Y_N_Z|T_N_Z)+
//   õ2 = (T_N_Z* T_N_Y_N_Z*|T_N_Y_N_Z*)         (printed "((T_N_Z)*(T_N_Y_N_Z)*|(T_N_Y_N_Z)*")
//   r2 = (T_N_Y|T_N_Z)+
//   õ3 = (T_X_N_Y* T_N_X*|T_N_Y_N_Z*)           (second sequence's trailing tokens and the fourth's
//                                                T_N_Y_N_Z before its m_3; printed
//                                                "((T_X_N_Y)*(T_N_X)*|(T_N_Y_N_Z)*")
//   r3 = T_N_Y*
TEST_CASE("learn: the Backward Jump worked example of section 4.2.5", "[learn]") {
    const std::vector<std::vector<Token>> sequences = {
        parse_tokens("T_Y T_Y T_Y_N_Z T_Y_N_Z T_N_Z T_N_Y_N_Z T_N_Y T_N_Y"),
        parse_tokens("T_Y T_Y T_Y_N_Z T_Y_N_Z T_N_Z T_N_Y_N_Z T_N_Y T_N_Y T_X_N_Y T_N_X"),
        parse_tokens("T_Y_N_Z T_Y T_Y_N_Z T_Y_N_Z T_N_Z T_N_Z T_N_Y_N_Z T_N_Y T_N_Y"),
        parse_tokens("T_Y T_Y T_Y_N_Z T_Y_N_Z T_N_Z T_N_Z T_N_Y_N_Z T_N_Y T_N_Y"),
    };
    const std::string learned = learn_pattern(sequences);
    CHECK(learned ==
          "T_Y_N_Z* T_Y* (T_Y|T_Y_N_Z)+ (T_Y_N_Z|T_N_Z)+ (T_N_Z* T_N_Y_N_Z*|T_N_Y_N_Z*) (T_N_Y|T_N_Z)+ "
          "(T_X_N_Y* T_N_X*|T_N_Y_N_Z*) T_N_Y*");
    const Pattern pattern = Pattern::compile(learned, "Backward Jump");
    // The thesis's printed result with its parentheses repaired.
    const Pattern thesis = Pattern::compile(
        "((T_Y_N_Z)*(T_Y)*)(T_Y_N_Z|T_Y)+(T_N_Z|T_Y_N_Z)+((T_N_Z)*(T_N_Y_N_Z)*|(T_N_Y_N_Z)*)"
        "(T_N_Z|T_N_Y)+((T_X_N_Y)*(T_N_X)*|(T_N_Y_N_Z)*)(T_N_Y)*",
        "Backward Jump (thesis)");
    CHECK(pattern.dfa().equivalent(thesis.dfa()));
    for (const auto& s : sequences) CHECK(pattern.matches(s));
    // The uncompressed first curve (T_Y T_Y was T_Y T_Y T_Y T_Y) and a near variant.
    CHECK(pattern.matches(parse_tokens("T_Y T_Y T_Y T_Y T_Y_N_Z T_Y_N_Z T_N_Z T_N_Y_N_Z T_N_Y T_N_Y")));
    CHECK(pattern.matches(parse_tokens("T_Y T_Y T_Y_N_Z T_Y_N_Z T_Y_N_Z T_N_Y T_N_Y T_N_Y")));
    // Mandatory parts cannot be skipped.
    CHECK_FALSE(pattern.matches(parse_tokens("T_Y T_Y T_N_Y T_N_Y")));
    CHECK_FALSE(pattern.matches(parse_tokens("T_X T_X")));
}

TEST_CASE("learn: mandatory, optional and all-equal optional parts", "[learn]") {
    // Same mandatory skeleton, the same single T_X between: a quick intentional gesture (plain token).
    CHECK(learn_pattern({parse_tokens("T_Y T_Y T_X T_Z T_Z T_Z"), parse_tokens("T_Y T_Y T_Y T_X T_Z T_Z")}) ==
          "T_Y+ T_X T_Z+");
    // Different optional parts become starred alternatives; a shorter mandatory sequence stars r_1.
    CHECK(learn_pattern({parse_tokens("T_Y T_Y T_X T_Z T_Z"), parse_tokens("T_N_X T_Y T_Y")}) ==
          "T_N_X* T_Y+ T_X* T_Z*");
    // No mandatory token anywhere: everything optional.
    CHECK(learn_pattern({parse_tokens("T_Y T_Z"), parse_tokens("T_Y")}) == "(T_Y* T_Z*|T_Y*)");
}

TEST_CASE("learn: every training sequence matches the learned pattern (property)", "[learn]") {
    std::mt19937_64 rng(20240611);
    const auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    const auto random_token = [&] { return static_cast<Token>(uniform(0, kTokenCount - 1)); };
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<Token> base;
        const int length = uniform(1, 6);
        while (static_cast<int>(base.size()) < length) {
            const Token t = random_token();
            if (base.empty() || base.back() != t) base.push_back(t);
        }
        std::vector<std::vector<Token>> expanded;
        const int count = uniform(2, 4);
        for (int k = 0; k < count; ++k) {
            std::vector<Token> s;
            for (const Token t : base) {
                if (uniform(0, 9) == 0) s.push_back(random_token());     // inserted single token
                if (uniform(0, 9) == 0) continue;                        // dropped token
                const int repeats = uniform(1, 5);
                for (int r = 0; r < repeats; ++r) s.push_back(t);
            }
            if (uniform(0, 9) == 0) s.push_back(random_token());
            if (s.empty()) s.push_back(base.front());
            expanded.push_back(s);
        }
        std::vector<std::vector<Token>> compressed;
        for (const auto& s : expanded) compressed.push_back(compress_runs(s));
        // The core is fed the compressed sequences half of the time, the raw ones otherwise.
        const std::string learned = learn_pattern(trial % 2 == 0 ? compressed : expanded);
        INFO("trial " << trial << ": " << learned);
        const Pattern pattern = Pattern::compile(learned, "learned");
        for (std::size_t k = 0; k < expanded.size(); ++k) {
            INFO("sequence " << k << ": " << format_tokens(expanded[k]));
            CHECK(pattern.matches(expanded[k]));
            CHECK(pattern.matches(compressed[k]));
        }
    }
}

TEST_CASE("learn: the DTW mean of time-shifted copies is the doodle itself", "[learn]") {
    SynthParams params;
    const smd::Track a = synthesize_word(parse_tokens("T_Y T_Z T_N_Y"), 0.3, params);
    smd::Track b = a; // same shape, moved and slowed down
    for (auto& s : b.samples) {
        s.t *= 1.5;
        s.p += glm::dvec3{1.0, 0.0, 2.0};
    }
    const smd::Track mean = mean_doodle({a, b}, a.size());
    REQUIRE(mean.size() == a.size());
    CHECK(mean.duration() == Approx(1.25 * a.duration()));
    for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(glm::distance(mean.samples[k].p, a.samples[k].p + glm::dvec3{0.5, 0.0, 1.0}) < 1e-9);
    }
}

TEST_CASE("learn: three human doodles learn a pattern that recognizes an unseen fourth", "[learn]") {
    const double rate = 90.0;
    const Pattern word = Pattern::compile("T_Y+ T_Y_N_Z+ T_N_Z+ T_N_Y+", "Backward Jump");
    const auto doodle = [&](std::uint64_t seed, double duration) {
        SynthParams params;
        params.rate_hz = rate;
        params.human = true;
        params.seed = seed;
        ActionRequest request;
        request.duration = duration;
        request.name = "Backward Jump";
        return synthesize_action(word, request, params);
    };
    const std::vector<smd::Track> examples = {doodle(11, 1.0), doodle(12, 1.1), doodle(13, 1.25)};
    const LearnedAction learned = learn_action(examples, rate);
    INFO("learned: " << learned.pattern);
    REQUIRE(learned.sequences.size() == 4);
    const Pattern pattern = Pattern::compile(learned.pattern, "learned");
    for (std::size_t k = 0; k < examples.size(); ++k) {
        INFO("example " << k << ": " << format_tokens(learned.sequences[k]));
        CHECK(learned.sequences[k] == tokens_of(examples[k], rate));
        CHECK(pattern.matches(learned.sequences[k]));
    }
    CHECK(pattern.matches(learned.sequences.back()));
    const smd::Track unseen = doodle(99, 1.15);
    INFO("unseen: " << format_tokens(tokens_of(unseen, rate)));
    CHECK(pattern.matches(tokens_of(unseen, rate)));
    // A different action is not recognized.
    SynthParams other;
    other.human = true;
    ActionRequest request;
    request.duration = 1.0;
    const smd::Track walk = synthesize_action(Pattern::compile("T_Z+ T_N_Y+ T_X+", "other"), request, other);
    CHECK_FALSE(pattern.matches(tokens_of(walk, rate)));
}

TEST_CASE("learn: bad input throws smd::Error with a clear message", "[learn]") {
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(learn_pattern({parse_tokens("T_Y T_Y")}), Contains("at least two"));
    CHECK_THROWS_WITH(learn_pattern({parse_tokens("T_Y"), {}}), Contains("sequence 2") && Contains("no motion"));
    CHECK_THROWS_AS(learn_pattern({}), smd::Error);

    SynthParams params;
    const smd::Track moving = synthesize_word(parse_tokens("T_Y T_Z"), 0.2, params);
    CHECK_THROWS_WITH(learn_action({moving}, 90.0), Contains("at least two examples"));
    smd::Track still;
    for (int k = 0; k < 50; ++k) {
        smd::Sample s;
        s.t = static_cast<double>(k) / 90.0;
        still.samples.push_back(s);
    }
    CHECK_THROWS_WITH(learn_action({moving, still}, 90.0), Contains("example 2") && Contains("no motion"));
    CHECK_THROWS_WITH(learn_action({smd::Track{}, moving}, 90.0), Contains("example 1") && Contains("no motion"));
    CHECK_THROWS_AS(mean_doodle({moving}, 10), smd::Error);
}
