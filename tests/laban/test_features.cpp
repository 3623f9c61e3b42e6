// Laban features (thesis §4.3, §4.4.1): names, analytic values on a helix, invariance to rigid
// motions of the whole take, the feature-set columns, and bad input.
#include "test_support.hpp"

#include <smd/error.hpp>
#include <smd/laban/features.hpp>

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>

using namespace smd;
using namespace smd::laban;

namespace {

// A helix of radius r and pitch c per radian, at angular rate w, the prop turning with it.
Track helix(double r, double c, double w, std::size_t n = 400, double dt = 1.0 / 200.0) {
    return test::make_track("prop", n, dt, [&](double t) {
        Sample s;
        s.p = {r * std::cos(w * t), c * w * t, r * std::sin(w * t)};
        s.q = glm::angleAxis(0.3 * t, glm::dvec3(0, 1, 0)) * glm::angleAxis(0.2 * t * t, glm::dvec3(1, 0, 0));
        return s;
    });
}

std::size_t index_of(const std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    REQUIRE(it != names.end());
    return static_cast<std::size_t>(it - names.begin());
}

} // namespace

TEST_CASE("the 50 statistics have stable, unique names", "[features]") {
    const auto& names = statistic_names();
    REQUIRE(names.size() == 50);
    REQUIRE(std::set<std::string>(names.begin(), names.end()).size() == 50);
    // Table 4.2's features are among them.
    for (const char* n : {"torsion_mean", "accel_mean", "speed_mean", "equi_affine_speed_std", "local_accel_up_std",
                          "local_speed_up_std", "local_jerk_up_std", "local_accel_up_mean", "local_jerk_up_mean",
                          "accel_std", "local_speed_up_mean", "equi_affine_speed_mean", "equi_affine_accel_mean"})
        CHECK(std::find(names.begin(), names.end(), n) != names.end());
    CHECK(names.front() == "speed_mean");
    CHECK(names[1] == "speed_std");
    CHECK(signal_names(kEuclidean).size() == 3);
    CHECK(signal_names(kEquiAffine).size() == 4);
    CHECK(signal_names(kMovingFrame).size() == 18);
    CHECK(signal_names(kAllFeatures).size() == 25);
}

TEST_CASE("feature sets parse and format", "[features]") {
    CHECK(parse_feature_sets("euclidean") == kEuclidean);
    CHECK(parse_feature_sets("euclidean+equi-affine") == (kEuclidean | kEquiAffine));
    CHECK(parse_feature_sets("euclidean+equi-affine+moving-frame") == kAllFeatures);
    CHECK(parse_feature_sets("all") == kAllFeatures);
    CHECK(format_feature_sets(kEquiAffine | kMovingFrame) == "equi-affine+moving-frame");
    CHECK(parse_feature_sets(format_feature_sets(kAllFeatures)) == kAllFeatures);
    CHECK_THAT(test::error_of([] { parse_feature_sets("euclidean+affine"); }),
               Catch::Contains("unknown set 'affine'"));
    CHECK_THAT(test::error_of([] { parse_feature_sets(""); }), Catch::Contains("unknown set ''"));
}

TEST_CASE("a helix has its analytic curvature, torsion and speed", "[features]") {
    const double r = 0.3, c = 0.1, w = 2.0;
    const Track track = helix(r, c, w);
    const Sequence seq = feature_sequence(track, kAllFeatures);
    const auto names = signal_names(kAllFeatures);
    REQUIRE(seq.frames == track.size());
    REQUIRE(seq.dimension == 25);
    // x → z while rising along +y turns clockwise about +y: a left-handed helix, so τ is negative.
    const double kappa = r / (r * r + c * c), tau = -c / (r * r + c * c);
    const double speed = w * std::sqrt(r * r + c * c);
    // Equi-affine speed |[v, v', v'']|^(1/6) of the helix: [v, a, j] = r² c w⁶.
    const double va = std::pow(r * r * c * std::pow(w, 6), 1.0 / 6.0);
    for (std::size_t t = 50; t < 350; t += 37) {
        CHECK(seq.at(t, index_of(names, "curvature")) == Approx(kappa).epsilon(1e-3));
        CHECK(seq.at(t, index_of(names, "torsion")) == Approx(tau).epsilon(1e-3));
        CHECK(seq.at(t, index_of(names, "equi_affine_speed")) == Approx(va).epsilon(1e-3));
        CHECK(seq.at(t, index_of(names, "equi_affine_accel")) == Approx(0.0).margin(1e-3));
    }
    // The segment statistics of a helix without rotation: the mean speed is the analytic one and it
    // barely varies.
    const Track still_prop = test::make_track("prop", 400, 1.0 / 200.0, [&](double t) {
        Sample s;
        s.p = {r * std::cos(w * t), c * w * t, r * std::sin(w * t)};
        return s;
    });
    const auto stats = segment_statistics(still_prop, 20, 379);
    const auto& snames = statistic_names();
    CHECK(stats[index_of(snames, "speed_mean")] == Approx(speed).epsilon(1e-4));
    CHECK(stats[index_of(snames, "speed_std")] == Approx(0.0).margin(1e-4));
    CHECK(stats[index_of(snames, "accel_mean")] == Approx(r * w * w).epsilon(1e-3));
    CHECK(stats[index_of(snames, "local_angular_speed_up_mean")] == Approx(0.0).margin(1e-12));
}

TEST_CASE("a prop moving along its own front axis has only a local front speed", "[features]") {
    const glm::dquat q = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 2, 3)));
    const Track track = test::make_track("prop", 100, 0.01, [&](double t) {
        Sample s;
        s.p = q * glm::dvec3(0, 0, 0.5 * t);
        s.q = q;
        return s;
    });
    const auto stats = segment_statistics(track);
    const auto& names = statistic_names();
    CHECK(stats[index_of(names, "local_speed_front_mean")] == Approx(0.5).epsilon(1e-9));
    CHECK(stats[index_of(names, "local_speed_left_mean")] == Approx(0.0).margin(1e-9));
    CHECK(stats[index_of(names, "local_speed_up_mean")] == Approx(0.0).margin(1e-9));
    CHECK(stats[index_of(names, "speed_mean")] == Approx(0.5).epsilon(1e-9));
    // A straight line has no curvature or torsion, and they are 0, not NaN.
    CHECK(stats[index_of(names, "curvature_mean")] == Approx(0.0).margin(1e-9));
    CHECK(stats[index_of(names, "torsion_std")] == Approx(0.0).margin(1e-9));
}

TEST_CASE("curvature and torsion are 0 where the prop is still, not its tremor's", "[features]") {
    // Still, a curved stroke, still again, with a 0.1 mm tremor throughout.
    const Track track = test::make_track("prop", 300, 0.01, [](double t) {
        const double u = std::clamp((t - 1.0) / 1.0, 0.0, 1.0);
        const double s = u * u * (3.0 - 2.0 * u);
        Sample x;
        x.p = {0.3 * std::sin(2.0 * s), 0.3 * (1.0 - std::cos(2.0 * s)), 0.05 * s};
        x.p += 1e-4 * glm::dvec3(std::sin(41.0 * t), std::cos(37.0 * t), std::sin(53.0 * t + 1.0));
        return x;
    });
    const Sequence seq = feature_sequence(track, kAllFeatures);
    const auto names = signal_names(kAllFeatures);
    const std::size_t kappa = index_of(names, "curvature"), tau = index_of(names, "torsion");
    for (std::size_t t : {20u, 60u, 250u, 290u}) {
        CHECK(seq.at(t, kappa) == 0.0);
        CHECK(seq.at(t, tau) == 0.0);
    }
    // Mid-stroke the path's own curvature, 1 / 0.3 m about.
    CHECK(seq.at(150, kappa) == Approx(1.0 / 0.3).epsilon(0.1));
}

TEST_CASE("features do not change when the whole take is moved rigidly", "[features]") {
    std::mt19937_64 rng(5);
    const Track track = test::make_track("prop", 300, 1.0 / 90.0, [](double t) {
        Sample s;
        s.p = {0.4 * std::sin(1.3 * t), 0.2 * std::cos(2.1 * t) + 0.1 * t, 0.3 * std::sin(0.7 * t + 1.0)};
        s.q = glm::angleAxis(0.9 * t, glm::normalize(glm::dvec3(0.2, 1, 0.4))) *
              glm::angleAxis(0.5 * std::sin(t), glm::dvec3(1, 0, 0));
        return s;
    });
    const Sequence base = feature_sequence(track, 10, 280, kAllFeatures);
    for (int trial = 0; trial < 5; ++trial) {
        const Sequence moved = feature_sequence(test::transformed(track, test::random_rigid(rng)), 10, 280, kAllFeatures);
        REQUIRE(moved.values.size() == base.values.size());
        double worst = 0.0;
        for (std::size_t i = 0; i < base.values.size(); ++i) {
            const double scale = std::max(1.0, std::abs(base.values[i]));
            worst = std::max(worst, std::abs(moved.values[i] - base.values[i]) / scale);
        }
        CHECK(worst < 1e-6);
    }
}

TEST_CASE("per-size features do not change when the take is scaled, and are the plain ones over its size",
          "[features]") {
    const auto curve = [](double k) {
        return test::make_track("prop", 300, 1.0 / 90.0, [k](double t) {
            Sample s;
            s.p = glm::dvec3{0.4 * std::sin(1.3 * t), 0.2 * std::cos(2.1 * t) + 0.1 * t, 0.3 * std::sin(0.7 * t + 1.0)} * k;
            s.q = glm::angleAxis(0.9 * t, glm::normalize(glm::dvec3(0.2, 1, 0.4))) *
                  glm::angleAxis(0.5 * std::sin(t), glm::dvec3(1, 0, 0));
            return s;
        });
    };
    const unsigned sets = kAllFeatures | kPerSize;
    const Sequence base = feature_sequence(curve(1.0), 10, 280, sets);
    for (const double k : {0.1, 0.37, 2.5, 40.0}) {
        const Sequence scaled = feature_sequence(curve(k), 10, 280, sets);
        REQUIRE(scaled.values.size() == base.values.size());
        double worst = 0.0;
        for (std::size_t i = 0; i < base.values.size(); ++i)
            worst = std::max(worst, std::abs(scaled.values[i] - base.values[i]) / std::max(1.0, std::abs(base.values[i])));
        INFO("scaled by " << k);
        CHECK(worst < 1e-6);
    }
    // Without per-size, the same curve at 40× reads 40× the speed: the rule is what removes it.
    const Sequence plain = feature_sequence(curve(1.0), 10, 280, kMovingFrame),
                   big = feature_sequence(curve(40.0), 10, 280, kMovingFrame);
    const auto linear_speed = [](const Sequence& q, std::size_t t) {
        return std::sqrt(q.at(t, 0) * q.at(t, 0) + q.at(t, 1) * q.at(t, 1) + q.at(t, 2) * q.at(t, 2));
    };
    CHECK(linear_speed(big, 100) == Approx(40.0 * linear_speed(plain, 100)).epsilon(1e-6));
    // Curvature times the size: a whole circle of radius r (its radius of gyration) reads 1.
    const double period = 3.14159265358979 * 200.0; // samples of one turn at 2 rad/s, 200 Hz
    const Sequence circle =
        feature_sequence(helix(0.3, 0.0, 2.0, 700), 0, std::size_t(std::lround(period)) - 1, kEquiAffine | kPerSize);
    CHECK(circle.at(300, 2) == Approx(1.0).epsilon(2e-3));
    CHECK(parse_feature_sets("all+per-size") == (kAllFeatures | kPerSize));
    CHECK(parse_feature_sets("euclidean+per-size") == (kEuclidean | kPerSize));
    CHECK(format_feature_sets(kAllFeatures | kPerSize) == "euclidean+equi-affine+moving-frame+per-size");
    CHECK(signal_names(kAllFeatures | kPerSize) == signal_names(kAllFeatures));
    // +log: the 50 statistics, then log(|x| + 1e-6) of each, named after them.
    CHECK(parse_feature_sets("all+log") == (kAllFeatures | kLogStatistics));
    CHECK(format_feature_sets(kEuclidean | kLogStatistics) == "euclidean+log");
    const std::vector<std::string> names = statistic_names(kEuclidean | kLogStatistics);
    REQUIRE(names.size() == 12);
    CHECK(names[6] == "log_abs_speed_mean");
    const Track track = curve(1.0);
    const std::vector<double> unlogged = segment_statistics(track, 10, 280, kEuclidean);
    const std::vector<double> logged = segment_statistics(track, 10, 280, kEuclidean | kLogStatistics);
    REQUIRE(logged.size() == 12);
    for (std::size_t k = 0; k < 6; ++k) {
        CHECK(logged[k] == unlogged[k]);
        CHECK(logged[6 + k] == Approx(std::log(std::abs(unlogged[k]) + 1e-6)).epsilon(1e-14));
    }
    CHECK(test::error_of([] { parse_feature_sets("per-size"); }) ==
          "feature sets 'per-size': per-size and log are rules on feature sets, name some");
}

TEST_CASE("a feature set's sequence is its columns of the full sequence", "[features]") {
    const Track track = helix(0.2, 0.05, 3.0, 120);
    const Sequence all = feature_sequence(track, 5, 100, kAllFeatures);
    const auto all_names = signal_names(kAllFeatures);
    for (unsigned sets : {unsigned{kEuclidean}, unsigned{kEquiAffine}, unsigned{kMovingFrame},
                          unsigned{kEuclidean | kMovingFrame}}) {
        const Sequence part = feature_sequence(track, 5, 100, sets);
        const auto names = signal_names(sets);
        REQUIRE(part.dimension == names.size());
        REQUIRE(part.frames == 96);
        for (std::size_t d = 0; d < names.size(); ++d) {
            const std::size_t col = index_of(all_names, names[d]);
            for (std::size_t t = 0; t < part.frames; t += 7) CHECK(part.at(t, d) == all.at(t, col));
        }
    }
}

TEST_CASE("a segment's features are the whole track's, cut", "[features]") {
    // Computed on the segment and a margin, they equal the whole track's derivatives cut to the
    // segment (κ and τ excluded: their stillness threshold is the segment's own).
    const Track track = test::make_track("prop", 400, 1.0 / 90.0, [](double t) {
        Sample s;
        s.p = {0.4 * std::sin(1.3 * t), 0.2 * std::cos(2.1 * t) + 0.1 * t, 0.3 * std::sin(0.7 * t + 1.0)};
        s.q = glm::angleAxis(0.9 * t, glm::normalize(glm::dvec3(0.2, 1, 0.4)));
        return s;
    });
    const unsigned sets = kEuclidean | kMovingFrame;
    const Sequence whole = feature_sequence(track, sets);
    for (const auto& [a, b] : {std::pair<std::size_t, std::size_t>{0, 20}, {3, 50}, {100, 180}, {390, 399}, {200, 200}}) {
        const Sequence part = feature_sequence(track, a, b, sets);
        REQUIRE(part.frames == b - a + 1);
        for (std::size_t t = 0; t < part.frames; ++t)
            for (std::size_t d = 0; d < part.dimension; ++d)
                CHECK(part.at(t, d) == Approx(whole.at(a + t, d)).epsilon(1e-12).margin(1e-12));
    }
}

TEST_CASE("bad input to the features is a located error", "[features]") {
    const Track track = helix(0.2, 0.05, 3.0, 50);
    CHECK_THAT(test::error_of([&] { feature_sequence(track, 10, 50); }), Catch::Contains("track 'prop'") &&
                                                                             Catch::Contains("[10, 50]"));
    CHECK_THAT(test::error_of([&] { feature_sequence(track, 20, 10); }), Catch::Contains("not inside"));
    Track one = track;
    one.samples.resize(1);
    CHECK_THAT(test::error_of([&] { segment_statistics(one); }), Catch::Contains("at least 2 samples"));
    Track nan = track;
    nan.samples[17].p.y = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(test::error_of([&] { segment_statistics(nan); }), Catch::Contains("sample 17") &&
                                                                     Catch::Contains("not finite"));
    Track backwards = track;
    backwards.samples[30].t = backwards.samples[29].t;
    CHECK_THAT(test::error_of([&] { segment_statistics(backwards); }), Catch::Contains("track 'prop'"));
    Track empty;
    empty.id = "e";
    CHECK_THAT(test::error_of([&] { feature_sequence(empty); }), Catch::Contains("empty track"));
}
