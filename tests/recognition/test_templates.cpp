// The template check (templates.hpp): a template path does not change under a rigid motion, a scale
// or another sampling rate of one gesture, and does change for another gesture; the DTW distance
// against an independent brute-force DTW, its bounded rotation alignment and its indifference to
// speed; apply_templates' re-reading rules on hand-built segment lists over a track of known
// gestures; and the templates learn_action keeps.
#include <smd/recognition/templates.hpp>

#include <smd/error.hpp>
#include <smd/recognition/learn.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/synth.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace smd::recognition;
using Catch::Matchers::Contains;
using smd::ActionSegment;
using smd::MatchKind;
using smd::Sample;
using smd::Track;

namespace {

constexpr double kTau = 6.283185307179586;

double min_jerk(double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// A gesture: the prop's pose at fraction s ∈ [0, 1] of its way.
using Gesture = std::function<Sample(double)>;

Sample pose(const glm::dvec3& p, const glm::dquat& q) {
    Sample s;
    s.p = p;
    s.q = q;
    return s;
}

// A polyline through `corners` with rounded corners: each stroke is a minimum-jerk ramp that starts
// before the previous one has ended, so the prop slows into a corner and cuts it without stopping.
glm::dvec3 rounded(const std::vector<glm::dvec3>& corners, double s) {
    const double strokes = static_cast<double>(corners.size() - 1);
    const double sigma = -0.25 / strokes + s * (1.0 + 0.5 / strokes);
    glm::dvec3 p = corners.front();
    for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
        const double centre = (static_cast<double>(k) + 0.5) / strokes;
        p += (corners[k + 1] - corners[k]) * min_jerk((sigma - centre) * strokes / 1.5 + 0.5);
    }
    return p;
}

// The prop turns along the way too, so that the rotation half of the points is not empty.
glm::dquat twist(double angle, const glm::dvec3& axis) { return glm::angleAxis(angle, glm::normalize(axis)); }

Gesture lissajous() {
    return [](double s) {
        return pose({0.3 * std::sin(kTau * s), 0.2 * std::sin(2.0 * kTau * s + 0.5), 0.1 * std::sin(3.0 * kTau * s)},
                    twist(0.5 * std::sin(kTau * s), {1.0, 2.0, 0.5}));
    };
}

Gesture letter_n() {
    return [](double s) {
        return pose(rounded({{0.0, 0.0, 0.0}, {0.0, 0.3, 0.02}, {0.2, 0.0, 0.05}, {0.2, 0.3, 0.08}}, s),
                    twist(0.4 * s, {0.0, 0.3, 1.0}));
    };
}

// A circle, drawn a little squashed (aspect) and tilted (lift), the prop rocking as it goes.
Gesture circle(double aspect = 1.0, double lift = 0.0) {
    return [=](double s) {
        return pose({0.2 * std::cos(kTau * s), 0.2 * aspect * std::sin(kTau * s), lift * std::sin(kTau * s)},
                    twist(0.3 * std::sin(kTau * s), {1.0, 0.0, 0.0}));
    };
}

Gesture zigzag() {
    return [](double s) {
        return pose(rounded({{0.0, 0.0, 0.0}, {0.1, 0.25, 0.0}, {0.2, 0.0, 0.0}, {0.3, 0.25, 0.0}, {0.4, 0.0, 0.0}}, s),
                    twist(0.2 * s, {0.0, 1.0, 0.0}));
    };
}

// A stroke out and back along one line with a twist of the wrist: unlike a circle or a zigzag.
Gesture swipe() {
    return [](double s) {
        return pose(rounded({{0.0, 0.0, 0.0}, {0.0, 0.0, 0.35}, {0.0, 0.0, 0.0}}, s),
                    twist(1.2 * std::sin(0.5 * kTau * s), {0.0, 0.0, 1.0}));
    };
}

// `gesture` drawn in `duration` seconds at `rate_hz`, its speed varied by `warp`:
// s(τ) = τ + warp sin(2πτ) / 2π with τ = t / duration (|warp| < 1 keeps the prop going forward).
Track drawn(const Gesture& gesture, double rate_hz, double duration = 1.5, double warp = 0.5) {
    const auto n = static_cast<std::size_t>(std::lround(duration * rate_hz)) + 1;
    return smd::test::make_track("prop", n, 1.0 / rate_hz, [&](double t) {
        const double tau = std::min(1.0, t / duration);
        return gesture(tau + warp * std::sin(kTau * tau) / kTau);
    });
}

Track scaled(Track track, double factor) {
    for (Sample& s : track.samples) s.p *= factor;
    return track;
}

TemplatePath path_of(const Track& track, const TemplateParams& params = {}) {
    const auto path = template_path(track, 0, track.size() - 1, params);
    REQUIRE(path.has_value());
    return *path;
}

// Both halves of every point turned by q: the path as the same gesture drawn turned.
TemplatePath turned(const TemplatePath& path, const glm::dquat& q) {
    TemplatePath out = path;
    for (TemplatePoint& p : out) {
        const glm::dvec3 a = q * glm::dvec3{p[0], p[1], p[2]}, b = q * glm::dvec3{p[3], p[4], p[5]};
        p = {a.x, a.y, a.z, b.x, b.y, b.z};
    }
    return out;
}

// Full DTW, written independently of the implementation's banded one: D(i, j) = |a_i − b_j| +
// min(D(i−1, j), D(i, j−1), D(i−1, j−1)) over the whole (n+1) × (m+1) table, D(n, m) / max(n, m).
double brute_force_dtw(const TemplatePath& a, const TemplatePath& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<double>> d(n + 1, std::vector<double>(m + 1, std::numeric_limits<double>::infinity()));
    d[0][0] = 0.0;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            double squared = 0.0;
            for (std::size_t c = 0; c < 6; ++c) squared += (a[i - 1][c] - b[j - 1][c]) * (a[i - 1][c] - b[j - 1][c]);
            d[i][j] = std::sqrt(squared) + std::min({d[i - 1][j], d[i][j - 1], d[i - 1][j - 1]});
        }
    return d[n][m] / static_cast<double>(std::max(n, m));
}

TemplatePath random_path(std::mt19937_64& rng, std::size_t points) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    TemplatePath path(points);
    for (TemplatePoint& p : path)
        for (double& c : p) c = u(rng);
    return path;
}

// --- a take of known gestures, for apply_templates ----------------------------------------------

constexpr double kRate = 90.0;

struct Piece {
    std::size_t first = 0, last = 0;
};

// Appends `part` (times shifted to follow on) and returns the samples it took.
Piece append(Track& track, const Track& part) {
    const double t0 = track.empty() ? 0.0 : track.samples.back().t + 1.0 / kRate;
    Piece piece{track.size(), track.size() + part.size() - 1};
    for (Sample s : part.samples) {
        s.t += t0 - part.samples.front().t;
        track.samples.push_back(s);
    }
    return piece;
}

// The prop held where it is for `seconds`.
Piece rest(Track& track, double seconds) {
    const Sample held = track.empty() ? Sample{} : track.samples.back();
    return append(track, smd::test::make_track("rest", static_cast<std::size_t>(seconds * kRate), 1.0 / kRate,
                                               [&](double) { return held; }));
}

// [rest, circle, rest, zigzag, rest, swipe, circle, rest]: each gesture drawn otherwise than its
// templates (another speed profile, size, place and orientation, the circle squashed and tilted),
// the swipe unlike any template, followed by a circle without a pause.
struct Scene {
    Track track;
    Piece rest0, circle, rest1, zigzag, rest2, swipe, circle2, rest3;
    smd::Library library;
};

const Scene& scene() {
    static const Scene s = [] {
        Scene out;
        std::mt19937_64 rng(2024);
        const auto placed = [&](const Track& t, double scale) {
            return smd::test::transformed(scaled(t, scale), smd::test::random_rigid(rng, 1.0));
        };
        out.track.id = "prop";
        out.rest0 = rest(out.track, 0.4);
        out.circle = append(out.track, placed(drawn(circle(0.85, 0.03), kRate, 1.1, 0.6), 1.3));
        out.rest1 = rest(out.track, 0.4);
        out.zigzag = append(out.track, placed(drawn(zigzag(), kRate, 1.4, -0.4), 0.7));
        out.rest2 = rest(out.track, 0.4);
        out.swipe = append(out.track, placed(drawn(swipe(), kRate, 0.9, 0.2), 1.0));
        out.circle2 = append(out.track, placed(drawn(circle(0.9), kRate, 1.0, -0.3), 0.8));
        out.rest3 = rest(out.track, 0.4);

        smd::ActionSpec round = smd::test::act("Circle", "T_X+ T_Y+ T_N_X+ T_N_Y+");
        round.templates = {path_of(drawn(circle(), 90.0, 1.2, 0.3)), path_of(scaled(drawn(circle(), 120.0, 1.6, -0.4), 0.5))};
        smd::ActionSpec zig = smd::test::act("Zigzag", "(T_X_Y T_X_N_Y)+");
        zig.templates = {path_of(drawn(zigzag(), 90.0, 1.0, 0.0)), path_of(drawn(zigzag(), 60.0, 1.3, 0.5))};
        out.library = smd::test::library_of(
            {smd::test::act("Idle", "T_STILL+"), round, zig, smd::test::act("Wave", "(R_Z R_N_Z)+")});
        return out;
    }();
    return s;
}

ActionSegment seg(const std::string& action, std::size_t first, std::size_t last, MatchKind match,
                  double distance = 0.0, const std::string& tokens = "") {
    const Track& track = scene().track;
    ActionSegment s;
    s.action = action;
    s.first = first;
    s.last = last;
    s.t0 = track.samples[first].t;
    s.t1 = track.samples[last].t;
    s.match = match;
    s.distance = distance;
    s.tokens = tokens;
    return s;
}
ActionSegment idle(const Piece& p) { return seg("Idle", p.first, p.last, MatchKind::exact, 0.0, "T_STILL"); }

// One line per segment, every field, so that a failed comparison shows what changed.
std::string describe(const std::vector<ActionSegment>& segments) {
    std::ostringstream out;
    out << std::setprecision(17);
    for (const ActionSegment& s : segments)
        out << s.action << " [" << s.first << ", " << s.last << "] " << s.t0 << "-" << s.t1 << " "
            << smd::to_string(s.match) << " " << s.distance << " '" << s.tokens << "'\n";
    return out.str();
}

// The segments after the check.
std::vector<ActionSegment> checked(std::vector<ActionSegment> segments, const TemplateParams& params = {}) {
    apply_templates(scene().track, scene().library, segments, params);
    return segments;
}

// Distance of samples [first, last] to `action`'s templates, computed through the public pieces.
double distance_to(const std::string& action, std::size_t first, std::size_t last, const TemplateParams& params = {}) {
    const auto path = template_path(scene().track, first, last, params);
    REQUIRE(path.has_value());
    return nearest_template(*path, *scene().library.find_action(action), params);
}

} // namespace

// --- template_path ------------------------------------------------------------------------------

TEST_CASE("templates: a path is centred, of unit RMS and has the asked number of points", "[templates]") {
    for (const Gesture& g : {lissajous(), letter_n(), circle(), swipe()}) {
        for (const std::size_t points : {std::size_t{3}, std::size_t{7}, kDefaultTemplatePoints, std::size_t{100}}) {
            TemplateParams params;
            params.points = points;
            const TemplatePath path = path_of(drawn(g, 90.0), params);
            REQUIRE(path.size() == points);
            TemplatePoint mean{};
            double squares = 0.0;
            for (const TemplatePoint& p : path)
                for (std::size_t c = 0; c < 6; ++c) {
                    mean[c] += p[c] / static_cast<double>(points);
                    squares += p[c] * p[c];
                }
            for (const double c : mean) CHECK(std::abs(c) < 1e-12);
            CHECK(std::sqrt(squares / static_cast<double>(points)) == Approx(1.0).epsilon(1e-12));
        }
    }
    // Two points would be the gesture's ends only, and a gesture that ends where it began (a
    // circle) would have no path at all: at least 3 are asked for.
    TemplateParams two;
    two.points = 2;
    const Track round = drawn(circle(), 90.0);
    CHECK_THROWS_AS(template_path(round, 0, round.size() - 1, two), smd::Error);
    CHECK_THROWS_AS(two.validate(), smd::Error);
}

// The path is in the gesture's own frame and size, resampled by length: a rigid motion of the whole
// take (positions and orientations) and a scale change nothing but rounding; another device rate
// only moves where the samples fall on the curve.
TEST_CASE("templates: paths survive rigid motion, scale and sampling rate, and tell gestures apart", "[templates]") {
    std::mt19937_64 rng(17);
    for (const Gesture& g : {lissajous(), letter_n()}) {
        const Track original = drawn(g, 90.0);
        const TemplatePath path = path_of(original);
        CHECK(template_distance(path, path) == 0.0);
        for (int trial = 0; trial < 5; ++trial) {
            const TemplatePath moved = path_of(smd::test::transformed(original, smd::test::random_rigid(rng)));
            CHECK(template_distance(moved, path, 0.2, 0.0) < 1e-9);
            for (std::size_t k = 0; k < path.size(); ++k)
                for (std::size_t c = 0; c < 6; ++c) CHECK(moved[k][c] == Approx(path[k][c]).margin(1e-9));
        }
        for (const double factor : {0.25, 4.0}) {
            INFO("scale " << factor);
            CHECK(template_distance(path_of(scaled(original, factor)), path, 0.2, 0.0) < 1e-9);
        }
        for (const double rate : {60.0, 250.0}) {
            INFO("rate " << rate);
            const double d = template_distance(path_of(drawn(g, rate)), path);
            CHECK(d < 0.05);
        }
    }
    const TemplatePath a = path_of(drawn(lissajous(), 90.0)), n = path_of(drawn(letter_n(), 90.0));
    CHECK(template_distance(a, n) > 0.2);
    CHECK(template_distance(n, a) > 0.2);
    CHECK(template_distance(path_of(drawn(circle(), 90.0)), path_of(drawn(zigzag(), 90.0))) > 0.2);
}

TEST_CASE("templates: a motionless stretch has no path, bad ranges throw", "[templates]") {
    const Track still = smd::test::make_track("still", 50, 1.0 / 90.0, [](double) {
        return pose({0.3, 1.2, -0.4}, twist(0.7, {1.0, 1.0, 0.0}));
    });
    CHECK_FALSE(template_path(still, 0, 49).has_value());
    // A single sample has no extent either.
    const Track moving = drawn(circle(), 90.0);
    CHECK_FALSE(template_path(moving, 10, 10).has_value());
    // Turning in place is motion: the rotation half of the points carries the path.
    const Track turning = smd::test::make_track("turning", 50, 1.0 / 90.0, [](double t) {
        return pose({0.3, 1.2, -0.4}, twist(2.0 * t, {0.0, 1.0, 0.0}));
    });
    const auto turn = template_path(turning, 0, 49);
    REQUIRE(turn.has_value());
    for (const TemplatePoint& p : *turn) CHECK(std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) == 0.0);
    // ... unless rotations weigh nothing.
    TemplateParams weightless;
    weightless.rotation_weight = 0.0;
    CHECK_FALSE(template_path(turning, 0, 49, weightless).has_value());

    CHECK_THROWS_AS(template_path(moving, 5, 4), smd::Error);
    CHECK_THROWS_AS(template_path(moving, 0, moving.size()), smd::Error);
    CHECK_THROWS_AS(template_path(Track{}, 0, 0), smd::Error);
    TemplateParams one;
    one.points = 1;
    CHECK_THROWS_AS(template_path(moving, 0, 10, one), smd::Error);
    CHECK_THROWS_AS(template_distance(TemplatePath{}, path_of(moving)), smd::Error);
    CHECK_THROWS_AS(template_distance(path_of(moving), TemplatePath{}), smd::Error);
}

// --- template_distance --------------------------------------------------------------------------

// With the band as wide as the paths and no rotation the distance is plain DTW, which the brute
// force computes over the whole table.
TEST_CASE("templates: unrotated full-band distance is brute-force DTW, and symmetric for equal lengths", "[templates]") {
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<std::size_t> length(5, 12);
    for (int trial = 0; trial < 200; ++trial) {
        const TemplatePath a = random_path(rng, length(rng)), b = random_path(rng, length(rng));
        INFO("trial " << trial << ": " << a.size() << " × " << b.size() << " points");
        CHECK(template_distance(a, b, 1.0, 0.0) == Approx(brute_force_dtw(a, b)).margin(1e-12));
        CHECK(template_distance(b, a, 1.0, 0.0) == Approx(brute_force_dtw(a, b)).margin(1e-12));
        CHECK(template_distance(a, a, 1.0, 0.0) == 0.0);
        // A band only takes alignments away.
        CHECK(template_distance(a, b, 0.1, 0.0) >= template_distance(a, b, 1.0, 0.0) - 1e-12);
        const TemplatePath c = random_path(rng, a.size());
        CHECK(template_distance(a, c, 0.2, 0.0) == Approx(template_distance(c, a, 0.2, 0.0)).margin(1e-12));
    }
}

// A letter slanted 30° is the same letter; one turned 120° is another gesture (a swipe left turned
// 180° is a swipe right), so the alignment stops at max_rotation.
TEST_CASE("templates: a turned path is aligned back up to max_rotation, and no further", "[templates]") {
    const glm::dvec3 axis = glm::normalize(glm::dvec3{1.0, 1.0, 0.3});
    const auto by = [&](const TemplatePath& path, double degrees) {
        return turned(path, glm::angleAxis(glm::radians(degrees), axis));
    };
    for (const bool letter : {true, false}) {
        const TemplatePath path = path_of(drawn(letter ? letter_n() : lissajous(), 90.0));
        const double aligned30 = template_distance(by(path, 30.0), path);
        const double plain30 = template_distance(by(path, 30.0), path, 0.2, 0.0);
        const double aligned120 = template_distance(by(path, 120.0), path);
        const double wide120 = template_distance(by(path, 120.0), path, 0.2, glm::radians(125.0));
        INFO((letter ? "letter" : "Lissajous") << " 30°: " << aligned30 << " (unaligned " << plain30 << "), 120°: "
                                                << aligned120 << " (bound 125°: " << wide120 << ")");
        CHECK(plain30 > 0.1);
        // A small turn leaves the plain DTW's pairs on the diagonal: Horn's rotation of them is the
        // exact inverse, and the repeated DTW finds the copy.
        CHECK(template_distance(by(path, 10.0), path) < 1e-6);
        CHECK(template_distance(by(path, 10.0), path, 0.2, 0.0) > 0.02);
        // The Lissajous curve comes near itself in many places, so the first DTW warps its pairs to
        // make up for part of the turn, and one rotation fitted to them finds only 22° of 30° (0.1
        // left); the repeated rounds reach the copy.
        CHECK(aligned30 < 1e-6);
        CHECK(wide120 < 1e-6);
        CHECK(aligned120 > 0.2);
        CHECK(aligned120 > aligned30 + 0.2);
        // The 120° path is turned the allowed 45° towards the other: it then lies 75° off.
        CHECK(aligned120 == Approx(template_distance(by(path, 75.0), path, 0.2, 0.0)).margin(0.02));
    }
}

// Resampling by length takes the speed out: only where the samples fall on the curve changes.
TEST_CASE("templates: one gesture drawn at different speeds measures near zero", "[templates]") {
    for (const Gesture& g : {lissajous(), letter_n(), zigzag()}) {
        const TemplatePath even = path_of(drawn(g, 90.0, 1.5, 0.0));
        CHECK(template_distance(path_of(drawn(g, 90.0, 1.5, 0.7)), even) < 0.05);
        CHECK(template_distance(path_of(drawn(g, 90.0, 0.8, -0.7)), even) < 0.05);
        CHECK(template_distance(path_of(drawn(g, 120.0, 3.0, 0.4)), even) < 0.05);
    }
}

// --- apply_templates ----------------------------------------------------------------------------

TEST_CASE("templates: the scene's gestures measure near their own templates and far from the others",
          "[templates]") {
    const Scene& s = scene();
    const double circle_d = distance_to("Circle", s.circle.first, s.circle.last);
    const double zigzag_d = distance_to("Zigzag", s.zigzag.first, s.zigzag.last);
    INFO("circle " << circle_d << ", zigzag " << zigzag_d);
    CHECK(circle_d < 0.2);
    CHECK(zigzag_d < 0.2);
    CHECK(distance_to("Zigzag", s.circle.first, s.circle.last) > 0.35);
    CHECK(distance_to("Circle", s.zigzag.first, s.zigzag.last) > 0.35);
    CHECK(distance_to("Circle", s.swipe.first, s.swipe.last) > 0.35);
    CHECK(distance_to("Zigzag", s.swipe.first, s.swipe.last) > 0.35);
    CHECK(distance_to("Circle", s.circle2.first, s.circle2.last) < 0.2);
}

TEST_CASE("templates: an exact match of an untemplated action stays, however near a template", "[templates]") {
    const Scene& s = scene();
    const std::vector<ActionSegment> before = {idle(s.rest0), seg("Wave", s.circle.first, s.circle.last, MatchKind::exact, 0.0, "R_Z R_N_Z"),
                                               idle(s.rest1)};
    TemplateParams generous;
    generous.accept = 10.0;
    generous.strict = 10.0;
    CHECK(describe(checked(before)) == describe(before));
    CHECK(describe(checked(before, generous)) == describe(before));

    // Nor is it swallowed into a span it shares with other pieces, though the whole span is a circle.
    const Piece c = s.circle;
    const std::size_t middle = (c.first + c.last) / 2;
    REQUIRE(distance_to("Circle", c.first, c.last) <= TemplateParams{}.strict);
    const std::vector<ActionSegment> shared = {idle(s.rest0), seg("Wave", c.first, middle, MatchKind::exact, 0.0, "R_Z R_N_Z"),
                                               seg("unknown", middle + 1, c.last, MatchKind::unknown, 0.0, "T_Y"),
                                               idle(s.rest1)};
    const std::vector<ActionSegment> out = checked(shared);
    INFO(describe(out));
    REQUIRE(out.size() == 4);
    CHECK(describe({out[0], out[1], out[3]}) == describe({shared[0], shared[1], shared[3]}));
    CHECK(out[2].first == middle + 1);
    CHECK(out[2].last == c.last);
}

// strict < accept: a pattern someone wrote (or "unknown") gives a span up only to a clearly nearer
// template; a span the templated actions read loosely goes to its nearest template more easily.
TEST_CASE("templates: approximate and unknown readings go to the nearest template within accept or strict",
          "[templates]") {
    const Scene& s = scene();
    const Piece c = s.circle;
    const double d = distance_to("Circle", c.first, c.last);
    const auto expect_circle = [&](const std::vector<ActionSegment>& out) {
        REQUIRE(out.size() == 3);
        CHECK(out[0].action == "Idle");
        CHECK(out[2].action == "Idle");
        CHECK(out[1].action == "Circle");
        CHECK(out[1].match == MatchKind::approximate);
        CHECK(out[1].distance == Approx(d).margin(1e-12));
        CHECK(out[1].first == c.first);
        CHECK(out[1].last == c.last);
    };
    const std::vector<ActionSegment> wave = {idle(s.rest0), seg("Wave", c.first, c.last, MatchKind::approximate, 1.5, "R_Z"),
                                             idle(s.rest1)};
    const std::vector<ActionSegment> unknown = {idle(s.rest0), seg("unknown", c.first, c.last, MatchKind::unknown, 0.0, "T_X"),
                                                idle(s.rest1)};
    const std::vector<ActionSegment> zigzag = {idle(s.rest0), seg("Zigzag", c.first, c.last, MatchKind::approximate, 1.0, "T_X_Y"),
                                               idle(s.rest1)};
    // Defaults: d is within strict, so all three are re-read.
    REQUIRE(d <= TemplateParams{}.strict);
    expect_circle(checked(wave));
    expect_circle(checked(unknown));
    expect_circle(checked(zigzag));
    CHECK(checked(wave)[1].tokens == "R_Z");

    // strict < d ≤ accept: only the templated reading gives way.
    TemplateParams between;
    between.strict = d / 2.0;
    between.accept = 2.0 * d;
    CHECK(describe(checked(wave, between)) == describe(wave));
    CHECK(describe(checked(unknown, between)) == describe(unknown));
    expect_circle(checked(zigzag, between));

    // accept < d: none does.
    TemplateParams tight;
    tight.strict = d / 4.0;
    tight.accept = d / 2.0;
    CHECK(describe(checked(zigzag, tight)) == describe(zigzag));
    CHECK(describe(checked(wave, tight)) == describe(wave));

    // An approximate reading already naming the nearest action is left as it was (its distance
    // stays the edit cost).
    const std::vector<ActionSegment> own = {seg("Circle", c.first, c.last, MatchKind::approximate, 2.0, "T_X")};
    CHECK(describe(checked(own)) == describe(own));
}

TEST_CASE("templates: a gesture read in pieces becomes one segment of the nearest template", "[templates]") {
    const Scene& s = scene();
    const Piece c = s.circle;
    const std::size_t a = c.first + (c.last - c.first) / 3, b = c.first + 2 * (c.last - c.first) / 3;
    const std::vector<ActionSegment> pieces = {
        idle(s.rest0),
        seg("Zigzag", c.first, a, MatchKind::approximate, 1.0, "T_X T_X_Y"),
        seg("unknown", a + 1, b, MatchKind::unknown, 0.0, ""),
        seg("Circle", b + 1, c.last, MatchKind::exact, 0.0, "T_N_X T_N_Y"),
        idle(s.rest1)};
    const std::vector<ActionSegment> out = checked(pieces);
    INFO(describe(out));
    REQUIRE(out.size() == 3);
    CHECK(describe({out[0]}) == describe({pieces[0]}));
    CHECK(describe({out[2]}) == describe({pieces[4]}));
    const ActionSegment& whole = out[1];
    CHECK(whole.action == "Circle");
    CHECK(whole.first == c.first);
    CHECK(whole.last == c.last);
    CHECK(whole.t0 == pieces[1].t0);
    CHECK(whole.t1 == pieces[3].t1);
    CHECK(whole.match == MatchKind::approximate);
    CHECK(whole.distance == Approx(distance_to("Circle", c.first, c.last)).margin(1e-12));
    // The empty tokens of the middle piece leave no double space.
    CHECK(whole.tokens == "T_X T_X_Y T_N_X T_N_Y");
}

TEST_CASE("templates: idle segments separate the spans and stay as they were", "[templates]") {
    const Scene& s = scene();
    const Piece c = s.circle, z = s.zigzag;
    const std::size_t cm = (c.first + c.last) / 2, zm = (z.first + z.last) / 2;
    const std::vector<ActionSegment> before = {
        idle(s.rest0),
        seg("Wave", c.first, cm, MatchKind::approximate, 1.0, "R_Z"),
        seg("unknown", cm + 1, c.last, MatchKind::unknown, 0.0, "T_Y"),
        idle(s.rest1),
        seg("Circle", z.first, zm, MatchKind::approximate, 1.0, "T_X"),
        seg("Circle", zm + 1, z.last, MatchKind::approximate, 0.5, "T_N_Y"),
        idle(s.rest2)};
    const std::vector<ActionSegment> out = checked(before);
    INFO(describe(out));
    REQUIRE(out.size() == 5);
    CHECK(describe({out[0], out[2], out[4]}) == describe({before[0], before[3], before[6]}));
    CHECK(out[1].action == "Circle");
    CHECK(out[1].first == c.first);
    CHECK(out[1].last == c.last);
    CHECK(out[1].tokens == "R_Z T_Y");
    CHECK(out[1].distance == Approx(distance_to("Circle", c.first, c.last)).margin(1e-12));
    CHECK(out[3].action == "Zigzag");
    CHECK(out[3].first == z.first);
    CHECK(out[3].last == z.last);
    CHECK(out[3].tokens == "T_X T_N_Y");
    CHECK(out[3].distance == Approx(distance_to("Zigzag", z.first, z.last)).margin(1e-12));
}

// A slow start or a hesitation inside a gesture reads as a brief pause: the motion across Idle
// segments shorter than bridge_seconds is tried whole, and a gesture cut by one is one segment again.
// A longer pause is not bridged.
TEST_CASE("templates: a brief Idle inside a gesture is bridged, a long one is not", "[templates]") {
    const Scene& s = scene();
    const Piece c = s.circle;
    const std::size_t a = c.first + (c.last - c.first) / 3, b = a + 12;  // 12 samples: 0.13 s
    const std::vector<ActionSegment> before = {
        idle(s.rest0),
        seg("Circle", c.first, a - 1, MatchKind::approximate, 1.0, "T_X"),
        seg("Idle", a, b, MatchKind::exact, 0.0, "T_STILL"),
        seg("unknown", b + 1, c.last, MatchKind::unknown, 0.0, "T_N_X T_N_Y"),
        idle(s.rest1)};
    const std::vector<ActionSegment> out = checked(before);
    INFO(describe(out));
    REQUIRE(out.size() == 3);
    CHECK(out[1].action == "Circle");
    CHECK(out[1].first == c.first);
    CHECK(out[1].last == c.last);
    CHECK(out[1].match == MatchKind::approximate);
    CHECK(out[1].tokens == "T_X T_STILL T_N_X T_N_Y");
    CHECK(out[1].distance == Approx(distance_to("Circle", c.first, c.last)).margin(1e-12));
    CHECK(describe({out[0], out[2]}) == describe({before[0], before[4]}));

    TemplateParams strict_pauses;
    strict_pauses.bridge_seconds = 0.1;  // the 0.13 s Idle now separates two spans
    const std::vector<ActionSegment> kept = checked(before, strict_pauses);
    INFO(describe(kept));
    REQUIRE(kept.size() == 5);
    CHECK(kept[2].action == "Idle");
    CHECK(kept[2].first == a);
    strict_pauses.bridge_seconds = -1.0;
    CHECK_THROWS_AS(strict_pauses.validate(), smd::Error);
}

TEST_CASE("templates: a motion unlike every template stays unknown", "[templates]") {
    const Scene& s = scene();
    const Piece w = s.swipe;
    REQUIRE(std::min(distance_to("Circle", w.first, w.last), distance_to("Zigzag", w.first, w.last)) >
            TemplateParams{}.strict);
    const std::vector<ActionSegment> before = {idle(s.rest2), seg("unknown", w.first, w.last, MatchKind::unknown, 0.0, "T_Z T_N_Z")};
    CHECK(describe(checked(before)) == describe(before));
}

// The whole span [swipe, circle] is like no template, so it stays; then its non-exact pieces are
// checked one by one: the unknown circle is a circle, the exact Wave stays exact.
TEST_CASE("templates: a span that stays has its non-exact segments checked alone", "[templates]") {
    const Scene& s = scene();
    const Piece w = s.swipe, c = s.circle2;
    REQUIRE(std::min(distance_to("Circle", w.first, c.last), distance_to("Zigzag", w.first, c.last)) >
            TemplateParams{}.strict);
    const std::vector<ActionSegment> before = {idle(s.rest2), seg("Wave", w.first, w.last, MatchKind::exact, 0.0, "R_Z R_N_Z"),
                                               seg("unknown", c.first, c.last, MatchKind::unknown, 0.0, "T_X T_Y"),
                                               idle(s.rest3)};
    const std::vector<ActionSegment> out = checked(before);
    INFO(describe(out));
    REQUIRE(out.size() == 4);
    CHECK(describe({out[0], out[1], out[3]}) == describe({before[0], before[1], before[3]}));
    CHECK(out[2].action == "Circle");
    CHECK(out[2].match == MatchKind::approximate);
    CHECK(out[2].first == c.first);
    CHECK(out[2].last == c.last);
    CHECK(out[2].tokens == "T_X T_Y");
    CHECK(out[2].distance == Approx(distance_to("Circle", c.first, c.last)).margin(1e-12));

    // Exact pieces are not checked alone: the exact Zigzag reading of the circle stays, though alone
    // it would give way to the circle's template (the exact-match rule below).
    const std::vector<ActionSegment> exact = {before[0], before[1],
                                              seg("Zigzag", c.first, c.last, MatchKind::exact, 0.0, "T_X_Y"), before[3]};
    REQUIRE(checked({exact[2]})[0].action == "Circle");
    CHECK(describe(checked(exact)) == describe(exact));
}

// Exact stays exact unless the other template is clearly (exact_margin) nearer than the action's own.
TEST_CASE("templates: an exact match of a templated action gives way only to a clearly nearer template",
          "[templates]") {
    const Scene& s = scene();
    const Piece c = s.circle;
    const double own = distance_to("Zigzag", c.first, c.last), nearer = distance_to("Circle", c.first, c.last);
    REQUIRE(nearer < TemplateParams{}.exact_margin * own);
    const std::vector<ActionSegment> zig = {seg("Zigzag", c.first, c.last, MatchKind::exact, 0.0, "T_X_Y T_X_N_Y")};
    const std::vector<ActionSegment> out = checked(zig);
    REQUIRE(out.size() == 1);
    CHECK(out[0].action == "Circle");
    CHECK(out[0].match == MatchKind::approximate);
    CHECK(out[0].distance == Approx(nearer).margin(1e-12));
    CHECK(out[0].tokens == "T_X_Y T_X_N_Y");

    TemplateParams margin;
    margin.exact_margin = 0.9 * nearer / own; // the circle is no longer nearer by the margin
    CHECK(describe(checked(zig, margin)) == describe(zig));
    TemplateParams accept;
    accept.accept = nearer / 2.0; // nor within accept
    CHECK(describe(checked(zig, accept)) == describe(zig));
    // The exact match of the nearest action itself stays.
    const std::vector<ActionSegment> round = {seg("Circle", c.first, c.last, MatchKind::exact, 0.0, "T_X T_Y")};
    CHECK(describe(checked(round)) == describe(round));
}

TEST_CASE("templates: disabled, or without templates, the check changes nothing, and bad params throw",
          "[templates]") {
    const Scene& s = scene();
    const Piece c = s.circle;
    const std::vector<ActionSegment> before = {idle(s.rest0), seg("unknown", c.first, c.last, MatchKind::unknown, 0.0, "T_X"),
                                               idle(s.rest1)};
    REQUIRE(checked(before)[1].action == "Circle"); // enabled, it would be re-read
    TemplateParams off;
    off.enabled = false;
    CHECK(describe(checked(before, off)) == describe(before));
    smd::Library bare = s.library;
    for (smd::ActionSpec& a : bare.actions) a.templates.clear();
    std::vector<ActionSegment> segments = before;
    apply_templates(s.track, bare, segments);
    CHECK(describe(segments) == describe(before));
    std::vector<ActionSegment> none;
    apply_templates(s.track, s.library, none);
    CHECK(none.empty());

    const auto throws = [&](const std::function<void(TemplateParams&)>& change, const std::string& field) {
        TemplateParams params;
        change(params);
        INFO(field);
        CHECK_THROWS_WITH(params.validate(), Contains(field));
        std::vector<ActionSegment> copy = before;
        CHECK_THROWS_WITH(apply_templates(s.track, s.library, copy, params), Contains(field));
    };
    throws([](TemplateParams& p) { p.points = 1; }, "points");
    throws([](TemplateParams& p) { p.points = smd::kMaxTemplatePoints + 1; }, "points");
    throws([](TemplateParams& p) { p.rotation_weight = -1.0; }, "rotation_weight");
    throws([](TemplateParams& p) { p.band = 0.0; }, "band");
    throws([](TemplateParams& p) { p.band = 1.5; }, "band");
    throws([](TemplateParams& p) { p.max_rotation = -0.1; }, "max_rotation");
    throws([](TemplateParams& p) { p.max_rotation = 4.0; }, "max_rotation");
    throws([](TemplateParams& p) { p.accept = 0.0; }, "accept");
    throws([](TemplateParams& p) { p.strict = std::numeric_limits<double>::quiet_NaN(); }, "strict");
    throws([](TemplateParams& p) { p.exact_margin = 1.5; }, "exact_margin");
    CHECK_NOTHROW(TemplateParams{}.validate());
}

// --- learn_action -------------------------------------------------------------------------------

// One template per example, over the samples of its motion tokens (the holds before and after are
// where the user waited, not the gesture).
TEST_CASE("templates: learn_action keeps one path per example, over its motion", "[templates]") {
    const double rate = 90.0;
    const Pattern word = Pattern::compile("T_Y+ T_Y_N_Z+ T_N_Z+ T_N_Y+", "Backward Jump");
    std::vector<Track> examples;
    for (const auto& [seed, duration] : {std::pair{11, 1.0}, std::pair{12, 1.1}, std::pair{13, 1.25}}) {
        SynthParams params;
        params.rate_hz = rate;
        params.human = true;
        params.seed = static_cast<std::uint64_t>(seed);
        ActionRequest request;
        request.duration = duration;
        examples.push_back(synthesize_action(word, request, params));
    }
    TemplateParams few;
    few.points = 12;
    const LearnedAction learned = learn_action(examples, rate, {}, {}, few);
    REQUIRE(learned.templates.size() == examples.size());
    for (std::size_t k = 0; k < examples.size(); ++k) {
        INFO("example " << k);
        const std::vector<TokenEvent> events = segment(examples[k], rate);
        const auto moving = [](const TokenEvent& e) { return e.token != kStill; };
        const auto first = std::find_if(events.begin(), events.end(), moving);
        const auto last = std::find_if(events.rbegin(), events.rend(), moving);
        REQUIRE(first != events.end());
        const auto expected = template_path(examples[k], first->first, last->last, few);
        REQUIRE(expected.has_value());
        REQUIRE(learned.templates[k].size() == 12);
        for (std::size_t j = 0; j < 12; ++j)
            for (std::size_t c = 0; c < 6; ++c) CHECK(learned.templates[k][j][c] == Approx((*expected)[j][c]).margin(1e-12));
    }
    // Three people's doodles of one word measure as one gesture.
    CHECK(template_distance(learned.templates[0], learned.templates[1]) < TemplateParams{}.accept);
    CHECK(template_distance(learned.templates[0], learned.templates[2]) < TemplateParams{}.accept);
    CHECK(learn_action(examples, rate).templates.front().size() == kDefaultTemplatePoints);
}
