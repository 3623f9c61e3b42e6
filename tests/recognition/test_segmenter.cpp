// The Segmenter (thesis §4.2.2): per-sample classification, the α run rule against an independent
// run-length formulation, agreement with moving_frame's velocities, streaming == batch (with and
// without Laplacian pre-smoothing), reset, and the invariances DESIGN §7 asks of recognition: rigid
// motion, scale 0.25–4× and device rate 60/90/120/250 Hz.
#include <smd/recognition/segmenter.hpp>

#include <smd/error.hpp>
#include <smd/moving_frame.hpp>
#include <smd/smoothing.hpp>
#include <smd/rotation.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

using namespace smd::recognition;
using smd::Sample;
using smd::Track;

namespace {

Token T(int sx, int sy, int sz) { return make_token(TokenKind::translation, sx, sy, sz); }
Token R(int sx, int sy, int sz) { return make_token(TokenKind::rotation, sx, sy, sz); }

std::vector<std::array<int, 3>> all_directions() {
    std::vector<std::array<int, 3>> out;
    for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy)
            for (int sz = -1; sz <= 1; ++sz)
                if (sx != 0 || sy != 0 || sz != 0) out.push_back({sx, sy, sz});
    return out;
}

glm::dvec3 unit(const std::array<int, 3>& s) {
    return glm::normalize(glm::dvec3(static_cast<double>(s[0]), static_cast<double>(s[1]), static_cast<double>(s[2])));
}

// --- synthetic doodles: strokes with minimum-jerk profiles, in the prop's frame -----------------

struct Stroke {
    enum class Kind { still, move, turn } kind = Kind::still;
    glm::dvec3 axis{0.0}; // local direction (Move) or rotation axis (Turn), unit
    double amount = 0.0;  // metres or radians
    double duration = 0.0;
    Token token = kStill; // what it should be recognized as
};

double min_jerk(double tau) { return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau); }

class Doodle {
public:
    explicit Doodle(std::vector<Stroke> strokes, glm::dquat q0 = glm::dquat(1, 0, 0, 0))
        : m_strokes(std::move(strokes)) {
        glm::dvec3 p(0.0);
        glm::dquat q = q0;
        double t = 0.0;
        for (const Stroke& s : m_strokes) {
            m_start.push_back({t, p, q});
            if (s.kind == Stroke::Kind::move) p += q * (s.axis * s.amount);
            if (s.kind == Stroke::Kind::turn) q = q * glm::angleAxis(s.amount, s.axis);
            t += s.duration;
        }
        m_end = {t, p, q};
    }

    double duration() const { return m_end.t; }

    Sample at(double t) const {
        for (std::size_t k = 0; k < m_strokes.size(); ++k) {
            const Stroke& s = m_strokes[k];
            const Sample& a = m_start[k];
            if (t >= a.t + s.duration) continue;
            const double e = min_jerk(std::clamp((t - a.t) / s.duration, 0.0, 1.0));
            Sample out{t, a.p, a.q};
            if (s.kind == Stroke::Kind::move) out.p = a.p + a.q * (s.axis * (s.amount * e));
            if (s.kind == Stroke::Kind::turn) out.q = a.q * glm::angleAxis(s.amount * e, s.axis);
            return out;
        }
        return Sample{t, m_end.p, m_end.q};
    }

    Track sample(double rate, double scale = 1.0) const {
        Track track;
        track.id = "doodle";
        const auto n = static_cast<std::size_t>(std::floor(duration() * rate + 1e-9)) + 1;
        for (std::size_t i = 0; i < n; ++i) {
            Sample s = at(static_cast<double>(i) / rate);
            s.p *= scale;
            track.samples.push_back(s);
        }
        return track;
    }

    // The intended collapsed token sequence.
    std::vector<Token> expected() const {
        std::vector<Token> out;
        for (const Stroke& s : m_strokes)
            if (out.empty() || out.back() != s.token) out.push_back(s.token);
        return out;
    }

private:
    std::vector<Stroke> m_strokes;
    std::vector<Sample> m_start;
    Sample m_end;
};

// Every translation direction and a dozen rotations, separated by stills.
Doodle standard_doodle() {
    std::vector<Stroke> strokes;
    const Stroke pause{Stroke::Kind::still, {}, 0.0, 0.35, kStill};
    strokes.push_back(Stroke{Stroke::Kind::still, {}, 0.0, 0.4, kStill});
    const auto dirs = all_directions();
    for (const auto& d : dirs) {
        strokes.push_back(Stroke{Stroke::Kind::move, unit(d), 0.25, 0.5, T(d[0], d[1], d[2])});
        strokes.push_back(pause);
    }
    for (std::size_t k = 0; k < dirs.size(); k += 2) {
        const auto& d = dirs[k];
        strokes.push_back(Stroke{Stroke::Kind::turn, unit(d), 1.5, 0.5, R(d[0], d[1], d[2])});
        strokes.push_back(pause);
    }
    return Doodle(std::move(strokes), glm::normalize(glm::dquat(0.9, 0.1, -0.3, 0.2)));
}

std::vector<Token> collapsed(const std::vector<TokenEvent>& events) {
    std::vector<Token> out;
    for (const TokenEvent& e : events)
        if (out.empty() || out.back() != e.token) out.push_back(e.token);
    return out;
}

struct Group {
    Token token;
    std::size_t count;
    double covered; // seconds covered by the group's tokens
};

std::vector<Group> groups(const std::vector<TokenEvent>& events, double rate) {
    std::vector<Group> out;
    for (const TokenEvent& e : events) {
        if (out.empty() || out.back().token != e.token) out.push_back(Group{e.token, 0, 0.0});
        ++out.back().count;
        out.back().covered += e.t1 - e.t0 + 1.0 / rate;
    }
    return out;
}

std::vector<std::string> names(const std::vector<Token>& tokens) {
    std::vector<std::string> out;
    for (Token t : tokens) out.push_back(token_name(t));
    return out;
}

// The α rule stated independently: every maximal run [a, b] of one class emits
// floor((b − a + 1) / (α + 1)) tokens, the k-th covering a + k(α+1) … a + (k+1)(α+1) − 1.
// The token rule as a run-length formulation: runs of identical classes, each emitting a token per
// α + 1 samples from its start. With `absorb`, a run of at most α samples between two runs of one
// class joins them first (left to right, so a merged run can absorb the next flicker too).
std::vector<TokenEvent> reference_rule(const std::vector<Token>& classes, const Track& track, std::size_t alpha,
                                       bool absorb = true) {
    struct Run {
        Token token;
        std::size_t first, length;
    };
    std::vector<Run> runs;
    for (std::size_t a = 0; a < classes.size();) {
        std::size_t b = a;
        while (b + 1 < classes.size() && classes[b + 1] == classes[a]) ++b;
        runs.push_back(Run{classes[a], a, b - a + 1});
        a = b + 1;
    }
    if (absorb) {
        std::vector<Run> merged;
        for (std::size_t i = 0; i < runs.size(); ++i) {
            if (!merged.empty() && runs[i].length <= alpha && i + 1 < runs.size() &&
                runs[i + 1].token == merged.back().token) {
                merged.back().length += runs[i].length + runs[i + 1].length;
                ++i;
                continue;
            }
            merged.push_back(runs[i]);
        }
        runs = merged;
    }
    std::vector<TokenEvent> out;
    for (const Run& run : runs)
        for (std::size_t k = 0; k < run.length / (alpha + 1); ++k) {
            const std::size_t first = run.first + k * (alpha + 1), last = first + alpha;
            out.push_back(TokenEvent{run.token, first, last, track.samples[first].t, track.samples[last].t});
        }
    return out;
}

// A track whose sample i ≥ 1 has the given class (sample 0 repeats sample 1's): translations at
// 0.5 m/s along the class's direction, rotations at 2 rad/s, stills not moving.
Track track_of_classes(const std::vector<Token>& steps, double rate, glm::dquat q0 = glm::dquat(1, 0, 0, 0)) {
    Track track;
    track.id = "steps";
    const double dt = 1.0 / rate;
    Sample s{0.0, glm::dvec3(0.3, 1.2, -0.4), q0};
    track.samples.push_back(s);
    for (std::size_t i = 0; i < steps.size(); ++i) {
        s.t = static_cast<double>(i + 1) * dt;
        const Token c = steps[i];
        if (kind_of(c) == TokenKind::translation) s.p += s.q * (unit(signs_of(c)) * (0.5 * dt));
        if (kind_of(c) == TokenKind::rotation) s.q = s.q * glm::angleAxis(2.0 * dt, unit(signs_of(c)));
        track.samples.push_back(s);
    }
    return track;
}

Track noisy(const Track& track, std::uint64_t seed, double position_sigma, double angle_sigma) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Track out = track;
    for (Sample& s : out.samples) {
        s.p += position_sigma * glm::dvec3(n(rng), n(rng), n(rng));
        const glm::dvec3 r = angle_sigma * glm::dvec3(n(rng), n(rng), n(rng));
        if (glm::length(r) > 0.0) s.q = glm::normalize(s.q * glm::angleAxis(glm::length(r), glm::normalize(r)));
    }
    return out;
}

std::vector<TokenEvent> stream(Segmenter& segmenter, const Track& track) {
    std::vector<TokenEvent> out;
    for (const Sample& s : track.samples) {
        REQUIRE(segmenter.push(s));
        for (const TokenEvent& e : segmenter.take_tokens()) out.push_back(e);
    }
    segmenter.finish();
    for (const TokenEvent& e : segmenter.take_tokens()) out.push_back(e);
    return out;
}

} // namespace

TEST_CASE("classify: every translation direction, at several speeds") {
    const Thresholds th;
    for (const auto& d : all_directions())
        for (double speed : {0.05, 0.7, 30.0}) {
            INFO(token_name(T(d[0], d[1], d[2])) << " at " << speed << " m/s");
            CHECK(classify(unit(d) * speed, glm::dvec3(0.0), th) == T(d[0], d[1], d[2]));
            // a rotation too small to matter next to the translation (|v| ≥ ρ|ω|)
            CHECK(classify(unit(d) * speed, glm::dvec3(0.0, speed, 0.0), th) == T(d[0], d[1], d[2]));
        }
}

TEST_CASE("classify: rotations, the ρ test and stillness") {
    const Thresholds th;  // ρ = 0.3 m/rad
    for (const auto& d : all_directions()) {
        INFO(token_name(R(d[0], d[1], d[2])));
        CHECK(classify(glm::dvec3(0.0), unit(d) * 2.0, th) == R(d[0], d[1], d[2]));
    }
    // ρ = 0.3: 0.5 m/s against 1 rad/s translates, 0.2 m/s against 1 rad/s rotates.
    CHECK(classify({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, th) == T(0, 0, 1));
    CHECK(classify({0.0, 0.0, 0.2}, {1.0, 0.0, 0.0}, th) == R(1, 0, 0));
    CHECK(classify({0.0, 0.0, 0.3}, {0.0, -1.0, 0.0}, th) == T(0, 0, 1));  // |v| = ρ|ω| is translation
    CHECK(classify({0.0, 0.0, 0.29}, {0.0, -1.0, 0.0}, th) == R(0, -1, 0));

    // Still: both below (or at) their thresholds; one of them above is motion.
    CHECK(classify({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, th) == kStill);
    CHECK(classify({0.005, 0.0, 0.0}, {0.0, 0.02, 0.0}, th) == kStill);
    CHECK(classify({kDefaultStillFloorSpeed, 0.0, 0.0}, {0.0, 0.0, 0.0}, th) == kStill);
    CHECK(classify({0.03, 0.0, 0.0}, {0.0, 0.0, 0.0}, th) == T(1, 0, 0));
    CHECK(classify({0.0, 0.0, 0.0}, {0.0, 0.0, -0.1}, th) == kStill);
    CHECK(classify({0.0, 0.0, 0.0}, {0.0, 0.0, -0.2}, th) == R(0, 0, -1));
    CHECK(classify({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, Thresholds{0.3, 0.0, 0.0, 0.5}) == kStill);
}

TEST_CASE("classify: an axis contributes from cos(pi/3) of the normalized vector") {
    const Thresholds th;
    // (1, 1.7)/|·| has x = 0.507, (1, 1.8)/|·| has x = 0.486.
    CHECK(classify({1.0, 1.7, 0.0}, {}, th) == T(1, 1, 0));
    CHECK(classify({1.0, 1.8, 0.0}, {}, th) == T(0, 1, 0));
    CHECK(classify({-1.0, 0.0, -1.7}, {}, th) == T(-1, 0, -1));
    CHECK(classify({-1.0, 0.0, -1.8}, {}, th) == T(0, 0, -1));
    CHECK(classify({}, {0.0, -1.7, 1.0}, th) == R(0, -1, 1));
    CHECK(classify({}, {0.0, -1.7, 0.95}, th) == R(0, -1, 0));
    // With axis_cos above 1/√3 no axis may qualify: the largest one is taken.
    const Thresholds strict{0.3, 0.01, 0.03, 0.9};
    CHECK(classify({0.6, -0.7, 0.5}, {}, strict) == T(0, -1, 0));
    CHECK(classify({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, strict) == R(1, 0, 0));
    // A unit vector always has a component ≥ 1/√3 > 0.5: the most diagonal one gets all three axes.
    CHECK(classify(glm::dvec3(-1.0, 1.0, -1.0), {}, th) == T(-1, 1, -1));
}

TEST_CASE("sensitivity: alpha = round(5 rate / 90), at least 1") {
    CHECK(sensitivity_samples(90.0) == 5);
    CHECK(sensitivity_samples(60.0) == 3);
    CHECK(sensitivity_samples(120.0) == 7);
    CHECK(sensitivity_samples(250.0) == 14);
    CHECK(sensitivity_samples(1.0) == 1);
    CHECK(sensitivity_samples(90.0, 0.1) == 9);
    CHECK_THROWS_AS(sensitivity_samples(0.0), smd::Error);
    CHECK_THROWS_AS(sensitivity_samples(std::nan("")), smd::Error);
    CHECK_THROWS_AS(Segmenter(-90.0), smd::Error);
    CHECK(Segmenter(250.0).alpha() == 14);
}

TEST_CASE("alpha rule: alpha samples emit nothing, alpha+1 one, 3 alpha + 3 three, ranges exact") {
    const double rate = 90.0;  // α = 5
    const Token S = kStill, X = T(1, 0, 0), Z = T(0, 0, 1), NY = T(0, -1, 0), RX = R(1, 0, 0);
    std::vector<Token> steps;
    auto add = [&](Token c, std::size_t n) { steps.insert(steps.end(), n, c); };
    add(S, 9);   // samples 0..9 (sample 0 takes sample 1's class): 10 still
    add(X, 5);   // 10..14: exactly α, nothing
    add(S, 10);  // 15..24
    add(Z, 6);   // 25..30: α + 1, one token
    add(S, 10);  // 31..40
    add(NY, 18); // 41..58: 3α + 3, three tokens
    add(RX, 17); // 59..75: 3α + 2, two tokens, 5 left over
    add(S, 6);   // 76..81
    const Track track = track_of_classes(steps, rate);
    SegmenterParams per_sample;  // the thesis's rule: per-sample velocities, short runs dropped
    per_sample.velocity_window_seconds = 0.0;
    per_sample.absorb_flicker = false;
    const std::vector<TokenEvent> got = segment(track, rate, per_sample);

    auto ev = [&](Token t, std::size_t a, std::size_t b) {
        return TokenEvent{t, a, b, track.samples[a].t, track.samples[b].t};
    };
    const std::vector<TokenEvent> want = {ev(S, 0, 5),   ev(S, 15, 20),  ev(Z, 25, 30),  ev(S, 31, 36),
                                          ev(NY, 41, 46), ev(NY, 47, 52), ev(NY, 53, 58), ev(RX, 59, 64),
                                          ev(RX, 65, 70), ev(S, 76, 81)};
    CHECK(got == want);
}

TEST_CASE("alpha rule: a short run between two runs of one class joins them (flicker), elsewhere it is dropped") {
    const double rate = 90.0;  // α = 5
    const Token S = kStill, X = T(1, 0, 0), XY = T(1, 1, 0), Z = T(0, 0, 1);
    std::vector<Token> steps;
    auto add = [&](Token c, std::size_t n) { steps.insert(steps.end(), n, c); };
    add(S, 9);   // 0..9
    add(X, 4);   // 10..13
    add(XY, 2);  // 14..15: flicker inside the X stroke
    add(X, 4);   // 16..19: X runs 10..19 (10 samples: one token, 4 left over)
    add(XY, 3);  // 20..22: another flicker
    add(X, 3);   // 23..25: 16 samples from 10: two tokens, 10..15 and 16..21
    add(Z, 3);   // 26..28: short, between X and S: dropped
    add(S, 12);  // 29..40
    const Track track = track_of_classes(steps, rate);
    SegmenterParams per_sample;
    per_sample.velocity_window_seconds = 0.0;
    auto ev = [&](Token t, std::size_t a, std::size_t b) {
        return TokenEvent{t, a, b, track.samples[a].t, track.samples[b].t};
    };
    CHECK(segment(track, rate, per_sample) ==
          std::vector<TokenEvent>{ev(S, 0, 5), ev(X, 10, 15), ev(X, 16, 21), ev(S, 29, 34), ev(S, 35, 40)});
    // Without absorption (the thesis's rule) the stroke breaks into runs of 4, 2, 4, 3, 3: no token.
    per_sample.absorb_flicker = false;
    CHECK(segment(track, rate, per_sample) == std::vector<TokenEvent>{ev(S, 0, 5), ev(S, 29, 34), ev(S, 35, 40)});
}

TEST_CASE("alpha rule on random class sequences matches the run-length formulation") {
    std::mt19937_64 rng(20240611);
    const std::vector<Token> palette = {kStill, T(1, 0, 0), T(-1, 1, 0), T(0, 0, -1), T(1, 1, 1), R(0, 1, 0), R(-1, 0, 1)};
    std::uniform_int_distribution<std::size_t> pick(0, palette.size() - 1);
    for (double rate : {60.0, 90.0, 250.0}) {
        for (int trial = 0; trial < 20; ++trial) {
            std::uniform_int_distribution<std::size_t> length(1, 3 * sensitivity_samples(rate) + 4);
            std::vector<Token> steps;
            for (int run = 0; run < 30; ++run) steps.insert(steps.end(), length(rng), palette[pick(rng)]);
            const Track track = track_of_classes(steps, rate, smd::test::random_rotation(rng));
            std::vector<Token> classes = steps;
            classes.insert(classes.begin(), steps.front());
            INFO("rate " << rate << ", trial " << trial);
            SegmenterParams per_sample;
            per_sample.velocity_window_seconds = 0.0;
            CHECK(segment(track, rate, per_sample) == reference_rule(classes, track, sensitivity_samples(rate)));
            per_sample.absorb_flicker = false;
            CHECK(segment(track, rate, per_sample) ==
                  reference_rule(classes, track, sensitivity_samples(rate), false));
        }
    }
}

TEST_CASE("per-sample classes are classify() of moving_frame's local velocities") {
    // Fixed reference speeds keep the thresholds constant, so classify can be applied by hand.
    std::mt19937_64 rng(7);
    const Track track = noisy(standard_doodle().sample(90.0), 11, 0.0005, 0.001);
    SegmenterParams params;
    params.reference_speed = 0.8;
    params.reference_angular = 4.0;
    params.velocity_window_seconds = 0.0;
    const Thresholds th{params.rho, 0.08, 0.4, params.axis_cos};
    const auto v = smd::local_linear_velocity(track);
    const auto w = smd::local_angular_velocity(track);
    std::vector<Token> classes;
    for (std::size_t i = 0; i < track.size(); ++i) classes.push_back(classify(v[i], w[i], th));
    const auto got = segment(track, 90.0, params);
    CHECK(got.size() > 100);
    CHECK(got == reference_rule(classes, track, 5));
}

TEST_CASE("windowed classes are classify() of the velocities across each sample's window") {
    // The default tokenizer measures v_i and ω_i across samples [i − h, i + h] (clamped to the track),
    // in sample i's frame; recomputed here from the definition.
    const Track track = noisy(standard_doodle().sample(90.0), 5, 0.0006, 0.002);
    SegmenterParams params;
    params.reference_speed = 0.8;
    params.reference_angular = 4.0;
    const std::size_t h = velocity_half_window(90.0, params.velocity_window_seconds);
    REQUIRE(h == 3);
    CHECK(velocity_half_window(60.0, 0.07) == 2);
    CHECK(velocity_half_window(250.0, 0.07) == 9);
    const Thresholds th{params.rho, 0.08, 0.4, params.axis_cos};
    std::vector<Token> classes;
    const std::size_t n = track.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Sample& a = track.samples[i >= h ? i - h : 0];
        const Sample& b = track.samples[std::min(n - 1, i + h)];
        const Sample& c = track.samples[i];
        const double dt = b.t - a.t;
        const glm::dvec3 v = glm::inverse(c.q) * (b.p - a.p) / dt;
        const glm::dvec3 w = (glm::inverse(c.q) * a.q) * smd::rotation_vector(glm::inverse(a.q) * b.q) / dt;
        classes.push_back(classify(v, w, th));
    }
    const auto got = segment(track, 90.0, params);
    CHECK(got.size() > 100);
    CHECK(got == reference_rule(classes, track, 5));
}

TEST_CASE("0.6 mm / 0.1 degree tracker jitter leaves still phases still and strokes whole") {
    // What real optical and lighthouse trackers measure, per sample: per-sample differences turn it
    // into 0.07 m/s of speed noise at 90 Hz (above the still floor); the window does not.
    const Doodle doodle = standard_doodle();
    const Track clean = doodle.sample(90.0);
    std::mt19937_64 rng(99);
    std::normal_distribution<double> position(0.0, 0.0006);
    std::normal_distribution<double> angle(0.0, 0.1 * 3.141592653589793 / 180.0);
    Track jittered = clean;
    for (Sample& s : jittered.samples) {
        s.p += glm::dvec3(position(rng), position(rng), position(rng));
        const glm::dvec3 axis = glm::normalize(glm::dvec3(angle(rng), angle(rng), angle(rng)) + glm::dvec3(1e-12));
        s.q = glm::normalize(s.q * glm::angleAxis(std::abs(angle(rng)) * std::sqrt(3.0), axis));
    }
    CHECK(names(collapsed(segment(jittered, 90.0))) == names(doodle.expected()));
    SegmenterParams per_sample;
    per_sample.velocity_window_seconds = 0.0;
    CHECK(names(collapsed(segment(jittered, 90.0, per_sample))) != names(doodle.expected()));
}

TEST_CASE("the standard doodle is recognized as drawn") {
    const Doodle doodle = standard_doodle();
    const auto events = segment(doodle.sample(90.0), 90.0);
    CHECK(names(collapsed(events)) == names(doodle.expected()));
    // Half-second strokes are long enough to repeat their token (§4.2.5).
    for (const Group& g : groups(events, 90.0)) CHECK(g.count >= 2);
}

TEST_CASE("streaming equals batch, with and without Laplacian pre-smoothing") {
    const Track track = noisy(standard_doodle().sample(90.0), 3, 0.001, 0.002);
    for (bool smooth : {false, true}) {
        for (int iterations : {1, 10}) {
            SegmenterParams params;
            params.smooth = smooth;
            params.smoothing.iterations = iterations;
            params.smoothing.lambda = 0.5;
            INFO("smooth " << smooth << ", iterations " << iterations);
            Segmenter segmenter(90.0, params);
            CHECK(segmenter.delay() ==
                  (smooth ? static_cast<std::size_t>(iterations) : 0) + velocity_half_window(90.0));
            // Tokens leave no later than `delay` samples after their last sample was pushed.
            std::vector<TokenEvent> streamed;
            for (std::size_t i = 0; i < track.size(); ++i) {
                REQUIRE(segmenter.push(track.samples[i]));
                for (const TokenEvent& e : segmenter.take_tokens()) {
                    CHECK(e.last + segmenter.delay() <= i);
                    streamed.push_back(e);
                }
            }
            segmenter.finish();
            for (const TokenEvent& e : segmenter.take_tokens()) streamed.push_back(e);
            const auto batch = segment(track, 90.0, params);
            CHECK(streamed == batch);
            CHECK(batch.size() > 100);
        }
    }
    // Batch smoothing is smooth_laplacian on the track, then segmentation.
    SegmenterParams params;
    params.smooth = true;
    CHECK(segment(track, 90.0, params) == segment(smd::smooth_laplacian(track, params.smoothing), 90.0));
    // Smoothing changes something on a noisy track (otherwise the comparisons above prove little).
    CHECK(segment(track, 90.0, params) != segment(track, 90.0));
}

TEST_CASE("streaming smoothing handles tracks shorter than the look-ahead") {
    SegmenterParams params;
    params.smooth = true;
    params.alpha_seconds = 1.0 / 90.0;  // α = 1, so short tracks emit
    for (std::size_t n : {0u, 1u, 2u, 3u, 5u, 12u}) {
        const Track track = track_of_classes(std::vector<Token>(n == 0 ? 0 : n - 1, T(0, 1, 0)), 90.0);
        Segmenter segmenter(90.0, params);
        INFO("n = " << n);
        CHECK(stream(segmenter, track) == segment(track, 90.0, params));
    }
}

TEST_CASE("reset gives a fresh segmenter; bad samples and pushes after finish are refused") {
    const Track a = noisy(standard_doodle().sample(120.0), 5, 0.001, 0.001);
    const Track b = standard_doodle().sample(120.0, 0.5);
    SegmenterParams params;
    params.smooth = true;
    Segmenter reused(120.0, params);
    const auto first = stream(reused, a);
    CHECK_FALSE(reused.push(b.samples[0]));  // finished
    reused.reset();
    CHECK(reused.samples() == 0);
    CHECK(reused.tokens().empty());
    Segmenter fresh(120.0, params);
    CHECK(stream(reused, b) == stream(fresh, b));
    reused.reset();
    CHECK(stream(reused, a) == first);

    Segmenter s(90.0);
    CHECK(s.push(Sample{0.0, {}, {}}));
    CHECK_FALSE(s.push(Sample{0.0, {}, {}}));   // time does not increase
    CHECK_FALSE(s.push(Sample{-1.0, {}, {}}));
    CHECK_FALSE(s.push(Sample{std::nan(""), {}, {}}));
    CHECK(s.push(Sample{0.1, {}, {}}));
    CHECK(s.samples() == 2);

    Track bad = a;
    bad.samples[40].t = bad.samples[39].t;
    try {
        segment(bad, 120.0);
        FAIL("no error");
    } catch (const smd::Error& e) {
        CHECK(e.location().where == "track 'doodle', sample 40");
    }
}

TEST_CASE("invalid parameters are refused with the parameter's name") {
    auto refuses = [](auto&& change, const std::string& name) {
        SegmenterParams p;
        change(p);
        try {
            Segmenter s(90.0, p);
            FAIL("accepted " << name);
        } catch (const smd::Error& e) {
            CHECK(e.location().where == "segmenter parameter '" + name + "'");
        }
    };
    refuses([](SegmenterParams& p) { p.rho = -0.1; }, "rho");
    refuses([](SegmenterParams& p) { p.still_floor_speed = std::nan(""); }, "still_floor_speed");
    refuses([](SegmenterParams& p) { p.still_relative = 1.0; }, "still_relative");
    refuses([](SegmenterParams& p) { p.reference_quantile = 0.0; }, "reference_quantile");
    refuses([](SegmenterParams& p) { p.axis_cos = 0.0; }, "axis_cos");
    refuses([](SegmenterParams& p) { p.alpha_seconds = 0.0; }, "alpha_seconds");
    refuses([](SegmenterParams& p) { p.smooth = true; p.smoothing.lambda = 1.5; }, "smoothing.lambda");
    refuses([](SegmenterParams& p) { p.smooth = true; p.smoothing.iterations = -1; }, "smoothing.iterations");
}

TEST_CASE("the speed quantile sketch: within a bin of the true quantile, exact under power-of-two scaling") {
    std::mt19937_64 rng(99);
    std::lognormal_distribution<double> speeds(-0.5, 0.8);
    Segmenter::SpeedQuantile q(0.75), scaled(0.75);
    std::vector<double> all;
    for (int i = 0; i < 5000; ++i) {
        const double s = speeds(rng);
        all.push_back(s);
        q.insert(s);
        scaled.insert(0.25 * s);
    }
    std::sort(all.begin(), all.end());
    const double truth = all[static_cast<std::size_t>(std::ceil(0.75 * 5000.0)) - 1];
    CHECK(q.count() == 5000);
    CHECK(q.value() == Approx(truth).epsilon(1.0 / 16.0));
    CHECK(scaled.value() == 0.25 * q.value());
    q.clear();
    CHECK(q.value() == 0.0);
    q.insert(3.0);
    CHECK(q.value() == Approx(3.0).epsilon(1.0 / 16.0));
}

TEST_CASE("tokens are invariant to rigid motions of the doodle") {
    std::mt19937_64 rng(424242);
    const Track original = standard_doodle().sample(90.0);
    const auto reference = segment(original, 90.0);
    for (int trial = 0; trial < 10; ++trial) {
        const auto rigid = smd::test::random_rigid(rng, 20.0);
        INFO("trial " << trial);
        CHECK(segment(smd::test::transformed(original, rigid), 90.0) == reference);
    }
}

TEST_CASE("tokens are invariant to the scale of the doodle, 0.25x to 4x") {
    const Doodle doodle = standard_doodle();
    const auto reference = segment(doodle.sample(90.0), 90.0);
    const auto reference_groups = groups(reference, 90.0);
    for (double scale : {0.25, 0.4, 0.5, 0.8, 1.7, 2.0, 3.0, 4.0}) {
        INFO("scale " << scale);
        const auto got = segment(doodle.sample(90.0, scale), 90.0);
        const auto got_groups = groups(got, 90.0);
        REQUIRE(names(collapsed(got)) == names(collapsed(reference)));
        // The relative stillness threshold scales with the doodle; only where the absolute floor is
        // the binding threshold (the first stroke, before the take's speed is known) can a run gain
        // or lose a sample, hence at most one token per stroke.
        std::size_t differing = 0;
        for (std::size_t k = 0; k < got_groups.size(); ++k) {
            CHECK(got_groups[k].count + 1 >= reference_groups[k].count);
            CHECK(got_groups[k].count <= reference_groups[k].count + 1);
            if (got_groups[k].count != reference_groups[k].count) ++differing;
        }
        CHECK(differing <= 2);
    }
}

TEST_CASE("tokens are invariant to the device rate: 60, 90, 120 and 250 Hz") {
    // α is a duration (5/90 s), so a run of L seconds emits floor(L / ((α+1)/rate)) tokens; (α+1)/rate is
    // 66.7 ms at 60, 90 and 120 Hz but 60 ms at 250 Hz (α rounds to 14), and runs begin and end on
    // different sample instants. So the collapsed sequence must agree exactly, and each group's covered
    // duration to within one emission (≤ 66.7 ms) plus a sample at each end.
    const Doodle doodle = standard_doodle();
    const auto reference = segment(doodle.sample(90.0), 90.0);
    const auto reference_groups = groups(reference, 90.0);
    REQUIRE(names(collapsed(reference)) == names(doodle.expected()));
    for (double rate : {60.0, 120.0, 250.0}) {
        INFO("rate " << rate);
        const auto got = segment(doodle.sample(rate), rate);
        REQUIRE(names(collapsed(got)) == names(collapsed(reference)));
        const auto got_groups = groups(got, rate);
        for (std::size_t k = 0; k < got_groups.size(); ++k) {
            INFO("group " << k << " " << token_name(got_groups[k].token));
            CHECK(std::abs(got_groups[k].covered - reference_groups[k].covered) <= 4.0 / 60.0 + 2.0 / 60.0 + 1e-9);
        }
    }
}

TEST_CASE("with tracker jitter and pre-smoothing the doodle is still recognized as drawn") {
    // 0.2 mm and 0.4 mrad of independent noise per 90 Hz sample: velocity noise of ~0.04 m/s and
    // ~0.1 rad/s, the order of a consumer tracker's jitter.
    const Doodle doodle = standard_doodle();
    SegmenterParams params;
    params.smooth = true;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        INFO("seed " << seed);
        const Track track = noisy(doodle.sample(90.0), seed, 0.0002, 0.0004);
        CHECK(names(collapsed(segment(track, 90.0, params))) == names(doodle.expected()));
    }
}

TEST_CASE("warm-up: a pause before the first stroke is still at every scale, and streaming = batch") {
    // The standard doodle starts with 0.4 s of rest. With 0.6 mm jitter scaled 4× (2.4 mm, windowed
    // ~0.05 m/s: above the 0.01 m/s floor), only the take's own speed tells rest from motion; the
    // warm-up holds the first samples until the take shows it.
    const Track base = noisy(standard_doodle().sample(90.0), 21, 0.0006, 0.001);
    for (const double s : {0.25, 1.0, 4.0}) {
        Track track = base;
        for (Sample& sample : track.samples) sample.p *= s;
        INFO("scale " << s);
        const auto events = segment(track, 90.0);
        REQUIRE(!events.empty());
        CHECK(events.front().token == kStill);
        CHECK(events.front().first == 0);
        SegmenterParams no_warmup;
        no_warmup.warmup_seconds = 0.0;
        if (s == 4.0) CHECK(segment(track, 90.0, no_warmup).front().token != kStill);
        // Streaming gives the same tokens; the held samples are classified once the take moves.
        Segmenter segmenter(90.0);
        std::vector<TokenEvent> streamed;
        for (const Sample& sample : track.samples) {
            segmenter.push(sample);
            for (const TokenEvent& e : segmenter.take_tokens()) streamed.push_back(e);
        }
        segmenter.finish();
        for (const TokenEvent& e : segmenter.take_tokens()) streamed.push_back(e);
        CHECK(streamed == events);
    }
    SegmenterParams bad;
    bad.warmup_seconds = -1.0;
    CHECK_THROWS_WITH(Segmenter(90.0, bad), Catch::Contains("warmup_seconds"));
}
