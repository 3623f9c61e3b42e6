// Kinematics and differential geometry (thesis §4.3): helix and circle against closed forms, the
// sign of torsion, invariance under rigid motions, scaling, degenerate tracks that must never give NaN,
// non-uniform finite differences and angular velocity from quaternions.
#include <smd/error.hpp>
#include <smd/kinematics.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::size_t kSkip = 8;  // interior samples: away from the one-sided end formulas

// Right-handed helix about +Z: r(t) = (a cos ωt, a sin ωt, b ωt). With s = ωt:
//   v = ω (−a sin s, a cos s, b), v̇ = ω² (−a cos s, −a sin s, 0), v̈ = ω³ (a sin s, −a cos s, 0)
//   v × v̇ = ω³ (a b sin s, −a b cos s, a²), |v × v̇| = ω³ a √(a² + b²), |v| = ω √(a² + b²)
//   κ = a / (a² + b²), [v, v̇, v̈] = ω⁶ a² b, τ = b / (a² + b²) > 0, V_a = ω (a² b)^(1/6), A_a = 0.
struct Helix {
    double a = 1.5, b = 0.4, omega = 1.3;
    double kappa() const { return a / (a * a + b * b); }
    double tau() const { return b / (a * a + b * b); }
    double equi_affine_speed() const { return omega * std::pow(a * a * b, 1.0 / 6.0); }
    double speed() const { return omega * std::sqrt(a * a + b * b); }
};

// 2000 samples over three turns.
smd::Track helix_track(const Helix& h, bool left_handed = false) {
    const std::size_t n = 2000;
    const double duration = 3.0 * 2.0 * kPi / h.omega;
    return smd::test::make_track("helix", n, duration / static_cast<double>(n - 1), [&](double t) {
        const double s = h.omega * t;
        // The left-handed one is the brief's r(t) = (a cos t, b t, a sin t): the y/z swap mirrors it.
        const glm::dvec3 p = left_handed ? glm::dvec3(h.a * std::cos(s), h.b * s, h.a * std::sin(s))
                                         : glm::dvec3(h.a * std::cos(s), h.a * std::sin(s), h.b * s);
        return smd::Sample{t, p, glm::angleAxis(0.3 * t, glm::dvec3(0, 1, 0))};
    });
}

smd::Track circle_track(double r, std::size_t n = 2000) {
    const double omega = 2.0;
    const double duration = 2.0 * 2.0 * kPi / omega;  // two turns
    return smd::test::make_track("circle", n, duration / static_cast<double>(n - 1), [&](double t) {
        return smd::Sample{t, {r * std::cos(omega * t), 0.5, -r * std::sin(omega * t)}, glm::dquat(1, 0, 0, 0)};
    });
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_all_finite(const smd::Kinematics& k, std::size_t n) {
    REQUIRE(k.size() == n);
    for (const auto* field : {&k.velocity, &k.acceleration, &k.jerk, &k.angular_velocity, &k.angular_acceleration,
                              &k.angular_jerk, &k.local_velocity, &k.local_acceleration, &k.local_jerk,
                              &k.local_angular_velocity}) {
        REQUIRE(field->size() == n);
        for (const glm::dvec3& v : *field) CHECK(finite(v));
    }
    for (const auto* field : {&k.t, &k.curvature, &k.torsion, &k.equi_affine_speed, &k.equi_affine_acceleration}) {
        REQUIRE(field->size() == n);
        for (double x : *field) CHECK(std::isfinite(x));
    }
}

double max_difference(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
    return worst;
}

} // namespace

TEST_CASE("helix: curvature, torsion, speed and equi-affine speed match the closed forms") {
    const Helix h;
    const smd::Track track = helix_track(h);
    const smd::Kinematics k = smd::compute_kinematics(track);
    check_all_finite(k, track.size());
    for (std::size_t i = kSkip; i + kSkip < k.size(); ++i) {
        INFO("sample " << i);
        CHECK(glm::length(k.velocity[i]) == Approx(h.speed()).epsilon(1e-4));
        CHECK(k.curvature[i] == Approx(h.kappa()).margin(1e-4));
        CHECK(k.torsion[i] == Approx(h.tau()).margin(1e-4));  // right-handed: τ > 0
        CHECK(k.equi_affine_speed[i] == Approx(h.equi_affine_speed()).epsilon(1e-4));
        CHECK(std::abs(k.equi_affine_acceleration[i]) < 1e-4 * h.equi_affine_speed() * h.omega);
    }
}

TEST_CASE("the mirrored helix (a cos t, b t, a sin t) has negative torsion and the same κ and V_a") {
    const Helix h{1.0, 0.5, 1.0};
    const smd::Kinematics k = smd::compute_kinematics(helix_track(h, true));
    for (std::size_t i = kSkip; i + kSkip < k.size(); ++i) {
        INFO("sample " << i);
        CHECK(k.curvature[i] == Approx(0.8).margin(1e-4));  // a / (a² + b²)
        CHECK(k.torsion[i] == Approx(-0.4).margin(1e-4));   // −b / (a² + b²): left-handed
        CHECK(k.equi_affine_speed[i] == Approx(std::pow(0.5, 1.0 / 6.0)).epsilon(1e-4));
    }
}

TEST_CASE("a circle of radius r has curvature 1/r and no torsion") {
    for (double r : {0.05, 0.3, 1.0, 4.0}) {
        const smd::Kinematics k = smd::compute_kinematics(circle_track(r));
        check_all_finite(k, 2000);
        for (std::size_t i = kSkip; i + kSkip < k.size(); ++i) {
            INFO("r = " << r << ", sample " << i);
            CHECK(k.curvature[i] == Approx(1.0 / r).epsilon(1e-4));
            CHECK(std::abs(k.torsion[i]) < 1e-6 / r);
            CHECK(k.equi_affine_speed[i] < 1e-3);  // planar: [v, v̇, v̈] = 0
        }
    }
}

TEST_CASE("κ, τ and V_a are invariant under random rigid motions; κ scales as 1/s") {
    const Helix h{0.8, 0.3, 2.0};
    const smd::Track track = helix_track(h);
    const smd::Kinematics k = smd::compute_kinematics(track);
    for (std::uint64_t seed : {11u, 12u, 13u, 14u}) {
        std::mt19937_64 rng(seed);
        const smd::Kinematics m = smd::compute_kinematics(smd::test::transformed(track, smd::test::random_rigid(rng)));
        for (std::size_t i = 0; i < k.size(); ++i) {
            INFO("seed " << seed << ", sample " << i);
            REQUIRE(m.curvature[i] == Approx(k.curvature[i]).epsilon(1e-7));
            REQUIRE(m.torsion[i] == Approx(k.torsion[i]).epsilon(1e-6));
            REQUIRE(m.equi_affine_speed[i] == Approx(k.equi_affine_speed[i]).epsilon(1e-7));
            REQUIRE(glm::length(m.velocity[i]) == Approx(glm::length(k.velocity[i])).epsilon(1e-9));
        }
        // The moving-frame quantities do not move at all.
        CHECK(max_difference(m.local_velocity, k.local_velocity) < 1e-7);
        CHECK(max_difference(m.local_acceleration, k.local_acceleration) < 1e-6);
        CHECK(max_difference(m.local_angular_velocity, k.local_angular_velocity) < 1e-9);
    }
    for (double scale : {0.2, 2.5}) {
        smd::Track scaled = track;
        for (auto& s : scaled.samples) s.p *= scale;
        const smd::Kinematics m = smd::compute_kinematics(scaled);
        for (std::size_t i = 0; i < k.size(); ++i) {
            REQUIRE(m.curvature[i] == Approx(k.curvature[i] / scale).epsilon(1e-9));
            REQUIRE(m.torsion[i] == Approx(k.torsion[i] / scale).epsilon(1e-7));  // jerk: third differences
            REQUIRE(m.equi_affine_speed[i] == Approx(k.equi_affine_speed[i] * std::sqrt(scale)).epsilon(1e-7));
        }
    }
}

TEST_CASE("straight lines and still tracks have no curvature or torsion, and nothing is NaN") {
    std::mt19937_64 rng(5);
    const smd::test::Rigid pose = smd::test::random_rigid(rng);
    const smd::Track line = smd::test::make_track("line", 500, 1.0 / 90.0, [&](double t) {
        return smd::Sample{t, pose.translation + (0.7 * t + 0.2 * t * t) * (pose.rotation * glm::dvec3(1, 0, 0)), pose.rotation};
    });
    const smd::Kinematics k = smd::compute_kinematics(line);
    check_all_finite(k, line.size());
    for (std::size_t i = 0; i < k.size(); ++i) {
        CHECK(std::abs(k.curvature[i]) < 1e-6);
        CHECK(k.torsion[i] == 0.0);
        CHECK(k.equi_affine_speed[i] < 1e-3);
        CHECK(glm::length(k.angular_velocity[i]) < 1e-12);
    }

    const smd::Track still = smd::test::make_track("still", 200, 0.01, [&](double) {
        return smd::Sample{0.0, pose.translation, pose.rotation};
    });
    const smd::Kinematics z = smd::compute_kinematics(still);
    check_all_finite(z, still.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
        CHECK(z.curvature[i] == 0.0);
        CHECK(z.torsion[i] == 0.0);
        CHECK(z.equi_affine_speed[i] == 0.0);
        CHECK(z.equi_affine_acceleration[i] == 0.0);
        CHECK(z.velocity[i] == glm::dvec3(0.0));
    }
}

TEST_CASE("tiny tracks: empty gives empty, 1, 2 and 3 samples give finite values") {
    CHECK(smd::compute_kinematics(smd::Track{}).size() == 0);
    CHECK(smd::compute_kinematics(smd::Track{}).curvature.empty());
    std::mt19937_64 rng(8);
    for (std::size_t n : {1u, 2u, 3u, 4u}) {
        smd::Track track;
        for (std::size_t i = 0; i < n; ++i)
            track.samples.push_back(smd::Sample{0.1 * static_cast<double>(i * i + i), smd::test::random_rigid(rng).translation,
                                                smd::test::random_rotation(rng)});
        const smd::Kinematics k = smd::compute_kinematics(track);
        INFO(n << " samples");
        check_all_finite(k, n);
        if (n == 1) {
            CHECK(k.velocity[0] == glm::dvec3(0.0));
            CHECK(k.angular_velocity[0] == glm::dvec3(0.0));
            CHECK(k.curvature[0] == 0.0);
        }
        if (n == 2) {
            const glm::dvec3 v = (track.samples[1].p - track.samples[0].p) / 0.2;
            CHECK(glm::length(k.velocity[0] - v) < 1e-12);
            CHECK(glm::length(k.velocity[1] - v) < 1e-12);
            CHECK(k.acceleration[0] == glm::dvec3(0.0));
        }
    }
}

TEST_CASE("non-uniform finite differences are exact for parabolas, ends included") {
    std::vector<double> t{0.0, 0.1, 0.13, 0.4, 0.41, 0.7, 1.2, 1.25};
    std::vector<double> f;
    std::vector<glm::dvec3> g;
    for (double x : t) {
        f.push_back(3.0 - 2.0 * x + 5.0 * x * x);
        g.push_back(glm::dvec3(x * x, -x, 4.0));
    }
    const std::vector<double> df = smd::differentiate(t, f);
    const std::vector<double> ddf = smd::differentiate(t, df);
    const std::vector<glm::dvec3> dg = smd::differentiate(t, g);
    for (std::size_t i = 0; i < t.size(); ++i) {
        CHECK(df[i] == Approx(-2.0 + 10.0 * t[i]).margin(1e-9));
        CHECK(ddf[i] == Approx(10.0).margin(1e-8));
        CHECK(glm::length(dg[i] - glm::dvec3(2.0 * t[i], -1.0, 0.0)) < 1e-9);
    }
    using Catch::Matchers::Contains;
    CHECK_THROWS_AS(smd::differentiate(t, std::vector<double>{1.0, 2.0}), smd::Error);
    CHECK_THROWS_WITH(smd::differentiate(std::vector<double>{0.0, 0.2, 0.2}, std::vector<double>{1, 2, 3}),
                      Contains("sample 2"));
    CHECK(smd::differentiate(std::vector<double>{}, std::vector<double>{}).empty());
    CHECK(smd::differentiate(std::vector<double>{1.0}, std::vector<double>{5.0}) == std::vector<double>{0.0});
}

TEST_CASE("angular velocity of a constant spin, in the world and in the prop frame") {
    std::mt19937_64 rng(21);
    const glm::dquat start = smd::test::random_rotation(rng);
    const glm::dvec3 axis = glm::normalize(glm::dvec3(0.5, 1.0, -0.25));
    const double omega = 2.5;
    smd::Track track;
    track.id = "spin";
    double t = 0.0;
    std::uniform_real_distribution<double> step(0.005, 0.02);  // irregular device timing
    for (int i = 0; i < 300; ++i) {
        glm::dquat q = glm::angleAxis(omega * t, axis) * start;
        if (i % 5 == 2) q = -q;  // sign flips are the same orientation
        track.samples.push_back(smd::Sample{t, glm::dvec3(0.0), q});
        t += step(rng);
    }
    const smd::Kinematics k = smd::compute_kinematics(track);
    check_all_finite(k, track.size());
    for (std::size_t i = 0; i < k.size(); ++i) {
        INFO("sample " << i);
        CHECK(glm::length(k.angular_velocity[i] - omega * axis) < 1e-9);
        CHECK(glm::length(k.angular_acceleration[i]) < 1e-6);
        const glm::dvec3 local = glm::inverse(track.samples[i].q) * (omega * axis);
        CHECK(glm::length(k.local_angular_velocity[i] - local) < 1e-9);
    }
}

TEST_CASE("moving-frame velocity of a prop facing world +X and moving forward") {
    const glm::dquat facing_x = glm::angleAxis(kPi / 2.0, glm::dvec3(0, 1, 0));
    const smd::Track track = smd::test::make_track("fwd", 50, 0.02, [&](double t) {
        return smd::Sample{t, {1.5 * t + 0.5 * t * t, 0.0, 0.0}, facing_x};
    });
    const smd::Kinematics k = smd::compute_kinematics(track);
    for (std::size_t i = 0; i < k.size(); ++i) {
        CHECK(glm::length(k.local_velocity[i] - glm::dvec3(0, 0, 1.5 + k.t[i])) < 1e-9);
        CHECK(glm::length(k.local_acceleration[i] - glm::dvec3(0, 0, 1.0)) < 1e-7);
        CHECK(glm::length(k.local_jerk[i]) < 1e-4);
    }
}

TEST_CASE("compute_kinematics rejects times that do not increase, naming the track") {
    smd::Track track;
    track.id = "right";
    track.samples.push_back(smd::Sample{0.0, glm::dvec3(0.0), glm::dquat(1, 0, 0, 0)});
    track.samples.push_back(smd::Sample{0.1, glm::dvec3(1.0), glm::dquat(1, 0, 0, 0)});
    track.samples.push_back(smd::Sample{0.05, glm::dvec3(2.0), glm::dquat(1, 0, 0, 0)});
    CHECK_THROWS_WITH(smd::compute_kinematics(track), Catch::Matchers::Contains("track 'right', sample 2"));
}

TEST_CASE("the scalar formulas handle degenerate vectors") {
    const glm::dvec3 zero(0.0);
    CHECK(smd::curvature(zero, glm::dvec3(1, 2, 3)) == 0.0);
    CHECK(smd::curvature(glm::dvec3(1e-12, 0, 0), glm::dvec3(0, 1, 0)) == 0.0);
    CHECK(smd::curvature(glm::dvec3(2, 0, 0), glm::dvec3(0, 4, 0)) == Approx(1.0));  // |v×a| / |v|³ = 8 / 8
    CHECK(smd::torsion(glm::dvec3(1, 0, 0), glm::dvec3(2, 0, 0), glm::dvec3(0, 0, 1)) == 0.0);
    CHECK(smd::torsion(glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 2)) == Approx(2.0));
    CHECK(smd::equi_affine_speed(glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -64)) == Approx(2.0));
    CHECK(smd::equi_affine_speed(zero, zero, zero) == 0.0);
    const double huge = 1e300;
    CHECK(std::isfinite(smd::equi_affine_speed(glm::dvec3(huge), glm::dvec3(huge, -huge, 0), glm::dvec3(0, 0, huge))));
    CHECK(std::isfinite(smd::torsion(glm::dvec3(huge, 0, 0), glm::dvec3(0, huge, 0), glm::dvec3(0, 0, huge))));
}
