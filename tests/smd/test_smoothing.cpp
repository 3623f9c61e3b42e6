// Laplacian and Savitzky–Golay smoothing (thesis §4.1.1): fixed end points, less high-frequency
// energy, exact polynomial reproduction, translation equivariance, parameter validation, and
// orientation smoothing on sign-consistent quaternions.
#include <smd/error.hpp>
#include <smd/smoothing.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace {

std::vector<glm::dvec3> clean_curve(std::size_t n) {
    std::vector<glm::dvec3> points(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = 4.0 * static_cast<double>(i) / static_cast<double>(n - 1);
        points[i] = glm::dvec3(std::sin(t), std::cos(2.0 * t), 0.5 * t);
    }
    return points;
}

std::vector<glm::dvec3> with_noise(const std::vector<glm::dvec3>& points, double sigma, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<glm::dvec3> out = points;
    for (auto& p : out) p += glm::dvec3(noise(rng), noise(rng), noise(rng));
    return out;
}

// Σ |p_{i+1} − 2 p_i + p_{i−1}|²: the high-frequency energy of a polyline.
double second_difference_energy(const std::vector<glm::dvec3>& p) {
    double sum = 0.0;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        const glm::dvec3 d = p[i + 1] - 2.0 * p[i] + p[i - 1];
        sum += glm::dot(d, d);
    }
    return sum;
}

double rms_distance(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += glm::dot(a[i] - b[i], a[i] - b[i]);
    return std::sqrt(sum / static_cast<double>(a.size()));
}

double max_distance(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
    return worst;
}

double rotation_angle(const glm::dquat& a, const glm::dquat& b) {
    const glm::dquat r = glm::conjugate(a) * b;
    return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::abs(r.w));
}

glm::dvec3 cubic(double x) {
    return {1.0 + 2.0 * x - 0.5 * x * x + 0.1 * x * x * x, -3.0 + 0.25 * x * x * x, 0.7 * x - 0.2 * x * x};
}

} // namespace

TEST_CASE("Laplacian smoothing keeps the ends and removes high-frequency noise") {
    const auto clean = clean_curve(400);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const auto noisy = with_noise(clean, 0.01, seed);
        const auto smooth = smd::smooth_laplacian(noisy, smd::LaplacianParams{});
        REQUIRE(smooth.size() == noisy.size());
        CHECK(smooth.front() == noisy.front());
        CHECK(smooth.back() == noisy.back());
        CHECK(second_difference_energy(smooth) < second_difference_energy(noisy) / 50.0);
        CHECK(rms_distance(smooth, clean) < 0.6 * rms_distance(noisy, clean));
    }
}

TEST_CASE("Laplacian smoothing flattens an alternating ±ε ripple") {
    // On a straight line (no second difference of its own) so only the ripple carries energy.
    std::vector<glm::dvec3> points(101);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const double t = 0.01 * static_cast<double>(i);
        points[i] = glm::dvec3(t, 2.0 * t + (i % 2 == 0 ? 1e-3 : -1e-3), -t);
    }
    const auto smooth = smd::smooth_laplacian(points, smd::LaplacianParams{});
    CHECK(smooth.front() == points.front());
    CHECK(smooth.back() == points.back());
    CHECK(second_difference_energy(smooth) < second_difference_energy(points) / 1000.0);
}

TEST_CASE("Laplacian smoothing updates all points from the previous iteration (Jacobi)") {
    const std::vector<glm::dvec3> points{{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    const auto out = smd::smooth_laplacian(points, smd::LaplacianParams{1, 1.0});
    CHECK(out[1].x == Approx(0.0));
    CHECK(out[2].x == Approx(0.5));  // Gauss–Seidel would give 0 here
    const auto half = smd::smooth_laplacian(points, smd::LaplacianParams{1, 0.5});
    CHECK(half[1].x == Approx(0.5));
    CHECK(half[2].x == Approx(0.25));
    const auto none = smd::smooth_laplacian(points, smd::LaplacianParams{0, 0.5});
    CHECK(none == points);
}

TEST_CASE("Laplacian smoothing of short inputs returns them unchanged") {
    const std::vector<glm::dvec3> two{{0, 0, 0}, {1, 2, 3}};
    CHECK(smd::smooth_laplacian(two, smd::LaplacianParams{}) == two);
    CHECK(smd::smooth_laplacian(std::vector<glm::dvec3>{}, smd::LaplacianParams{}).empty());
}

TEST_CASE("Laplacian smoothing rejects bad parameters, naming them") {
    const std::vector<glm::dvec3> points = clean_curve(10);
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(smd::smooth_laplacian(points, smd::LaplacianParams{-1, 0.5}), Contains("iterations"));
    CHECK_THROWS_WITH(smd::smooth_laplacian(points, smd::LaplacianParams{10, 0.0}), Contains("lambda"));
    CHECK_THROWS_WITH(smd::smooth_laplacian(points, smd::LaplacianParams{10, 1.5}), Contains("lambda"));
    CHECK_THROWS_AS(smd::smooth_laplacian(points, smd::LaplacianParams{10, std::nan("")}), smd::Error);
    CHECK_THROWS_WITH(smd::smooth_orientations(smd::Track{}, smd::LaplacianParams{10, -0.1}), Contains("lambda"));
}

TEST_CASE("track smoothing changes positions only") {
    const auto clean = clean_curve(50);
    const auto noisy = with_noise(clean, 0.02, 7);
    smd::Track track;
    track.id = "left";
    track.character = "fox";
    for (std::size_t i = 0; i < noisy.size(); ++i)
        track.samples.push_back(
            smd::Sample{0.3 + 0.01 * static_cast<double>(i), noisy[i], glm::angleAxis(0.1 * static_cast<double>(i), glm::dvec3(0, 1, 0))});
    for (const smd::Track& out : {smd::smooth_laplacian(track), smd::smooth_savitzky_golay(track)}) {
        REQUIRE(out.size() == track.size());
        CHECK(out.id == "left");
        CHECK(out.character == "fox");
        bool moved = false;
        for (std::size_t i = 0; i < out.size(); ++i) {
            CHECK(out.samples[i].t == track.samples[i].t);
            CHECK(out.samples[i].q == track.samples[i].q);
            moved = moved || out.samples[i].p != track.samples[i].p;
        }
        CHECK(moved);
        CHECK(out.samples.front().p == track.samples.front().p);
        CHECK(out.samples.back().p == track.samples.back().p);
    }
}

TEST_CASE("Savitzky-Golay has the textbook coefficients") {
    // Window 5, quadratic/cubic: (−3, 12, 17, 12, −3) / 35 (Savitzky and Golay 1964, table I).
    std::vector<glm::dvec3> impulse(21, glm::dvec3(0.0));
    impulse[10] = glm::dvec3(1.0, 2.0, -1.0);
    for (int order : {2, 3}) {
        const auto out = smd::smooth_savitzky_golay(impulse, smd::SavitzkyGolayParams{5, order});
        CHECK(out[10].x == Approx(17.0 / 35.0).margin(1e-14));
        CHECK(out[9].x == Approx(12.0 / 35.0).margin(1e-14));
        CHECK(out[11].y == Approx(24.0 / 35.0).margin(1e-14));
        CHECK(out[8].z == Approx(3.0 / 35.0).margin(1e-14));
        CHECK(out[12].x == Approx(-3.0 / 35.0).margin(1e-14));
        CHECK(out[7].x == Approx(0.0).margin(1e-14));
    }
    // Window 7, cubic: (−2, 3, 6, 7, 6, 3, −2) / 21.
    const auto out7 = smd::smooth_savitzky_golay(impulse, smd::SavitzkyGolayParams{7, 3});
    CHECK(out7[10].x == Approx(7.0 / 21.0).margin(1e-14));
    CHECK(out7[13].x == Approx(-2.0 / 21.0).margin(1e-14));
}

TEST_CASE("Savitzky-Golay reproduces a polynomial of its order everywhere, ends included") {
    std::vector<glm::dvec3> points(40);
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = cubic(-2.0 + 0.1 * static_cast<double>(i));
    for (int window : {5, 9, 15, 21}) {
        const auto out = smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{window, 3});
        CHECK(max_distance(out, points) < 1e-9);
    }
    // Higher orders reproduce the cubic too; order 4 reproduces a quartic.
    std::vector<glm::dvec3> quartic = points;
    for (std::size_t i = 0; i < quartic.size(); ++i) {
        const double x = -2.0 + 0.1 * static_cast<double>(i);
        quartic[i].x += 0.05 * x * x * x * x;
    }
    CHECK(max_distance(smd::smooth_savitzky_golay(quartic, smd::SavitzkyGolayParams{11, 4}), quartic) < 1e-9);
    CHECK(max_distance(smd::smooth_savitzky_golay(quartic, smd::SavitzkyGolayParams{11, 3}), quartic) > 1e-4);
}

TEST_CASE("Savitzky-Golay removes noise and keeps the end points") {
    const auto clean = clean_curve(400);
    const auto noisy = with_noise(clean, 0.01, 11);
    const auto smooth = smd::smooth_savitzky_golay(noisy, smd::SavitzkyGolayParams{15, 3});
    CHECK(smooth.front() == noisy.front());
    CHECK(smooth.back() == noisy.back());
    CHECK(second_difference_energy(smooth) < second_difference_energy(noisy) / 20.0);
    CHECK(rms_distance(smooth, clean) < 0.6 * rms_distance(noisy, clean));
}

TEST_CASE("Savitzky-Golay leaves inputs shorter than the window unchanged") {
    const auto points = with_noise(clean_curve(8), 0.01, 5);
    CHECK(smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{9, 3}) == points);
    CHECK(smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{1, 0}) == points);
    CHECK(smd::smooth_savitzky_golay(std::vector<glm::dvec3>{}, smd::SavitzkyGolayParams{}).empty());
}

TEST_CASE("Savitzky-Golay rejects bad parameters, naming them") {
    const auto points = clean_curve(30);
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{8, 3}), Contains("window"));
    CHECK_THROWS_WITH(smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{-3, 1}), Contains("window"));
    CHECK_THROWS_WITH(smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{3, 3}), Contains("order"));
    CHECK_THROWS_WITH(smd::smooth_savitzky_golay(points, smd::SavitzkyGolayParams{9, -1}), Contains("order"));
    // Validated even when the input is too short to be filtered.
    CHECK_THROWS_AS(smd::smooth_savitzky_golay(std::vector<glm::dvec3>{}, smd::SavitzkyGolayParams{4, 3}), smd::Error);
}

TEST_CASE("Laplacian and Savitzky-Golay smoothing commute with translation") {
    const auto noisy = with_noise(clean_curve(120), 0.02, 21);
    const glm::dvec3 offset(12.5, -3.0, 7.25);
    std::vector<glm::dvec3> moved = noisy;
    for (auto& p : moved) p += offset;

    auto a = smd::smooth_laplacian(noisy, smd::LaplacianParams{});
    auto b = smd::smooth_laplacian(moved, smd::LaplacianParams{});
    for (auto& p : a) p += offset;
    CHECK(max_distance(a, b) < 1e-12);

    auto c = smd::smooth_savitzky_golay(noisy, smd::SavitzkyGolayParams{9, 3});
    auto d = smd::smooth_savitzky_golay(moved, smd::SavitzkyGolayParams{9, 3});
    for (auto& p : c) p += offset;
    CHECK(max_distance(c, d) < 1e-12);
}

TEST_CASE("make_sign_consistent keeps rotations and removes hemisphere jumps") {
    std::mt19937_64 rng(3);
    std::vector<smd::Sample> samples;
    const glm::dvec3 axis = glm::normalize(glm::dvec3(1, 2, -1));
    for (int i = 0; i < 50; ++i) {
        glm::dquat q = glm::angleAxis(0.2 * i, axis);  // wraps past 2π: a sign change on its own
        if (rng() % 2 == 0) q = -q;
        samples.push_back(smd::Sample{0.01 * i, glm::dvec3(0.0), q});
    }
    const std::vector<smd::Sample> original = samples;
    smd::make_sign_consistent(samples);
    CHECK(samples.front().q == original.front().q);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        CHECK(std::abs(glm::dot(samples[i].q, original[i].q)) == Approx(1.0));
        if (i > 0) CHECK(glm::dot(samples[i - 1].q, samples[i].q) > 0.0);
    }
}

TEST_CASE("orientation smoothing: ends fixed, unit quaternions, closer to the clean rotation, blind to signs") {
    const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, 1.0, 0.2));
    const glm::dquat base = glm::angleAxis(0.7, glm::dvec3(1, 0, 0));
    std::mt19937_64 rng(17);
    std::normal_distribution<double> noise(0.0, 0.02);
    smd::Track clean, noisy, flipped;
    for (int i = 0; i < 200; ++i) {
        const double t = 0.01 * i;
        const glm::dquat q = base * glm::angleAxis(1.5 * t, axis);
        const glm::dquat wobble =
            glm::angleAxis(std::abs(noise(rng)) + 1e-6, glm::normalize(glm::dvec3(noise(rng), noise(rng), noise(rng))));
        clean.samples.push_back(smd::Sample{t, glm::dvec3(0.0), q});
        noisy.samples.push_back(smd::Sample{t, glm::dvec3(0.0), glm::normalize(wobble * q)});
        flipped.samples.push_back(noisy.samples.back());
        if (i % 3 == 1) flipped.samples.back().q = -flipped.samples.back().q;
    }
    const smd::Track smooth = smd::smooth_orientations(noisy);
    const smd::Track smooth_flipped = smd::smooth_orientations(flipped);
    CHECK(smooth.samples.front().q == noisy.samples.front().q);
    CHECK(smooth.samples.back().q == noisy.samples.back().q);
    CHECK(smooth_flipped.samples.back().q == flipped.samples.back().q);
    double error_noisy = 0.0, error_smooth = 0.0;
    for (std::size_t i = 0; i < smooth.size(); ++i) {
        CHECK(glm::length(smooth.samples[i].q) == Approx(1.0).epsilon(1e-12));
        CHECK(smooth.samples[i].p == noisy.samples[i].p);
        CHECK(smooth.samples[i].t == noisy.samples[i].t);
        // Same rotations whatever the input signs, and each output keeps its input's hemisphere.
        CHECK(rotation_angle(smooth.samples[i].q, smooth_flipped.samples[i].q) < 1e-9);
        CHECK(glm::dot(smooth_flipped.samples[i].q, flipped.samples[i].q) > 0.0);
        error_noisy += rotation_angle(noisy.samples[i].q, clean.samples[i].q);
        error_smooth += rotation_angle(smooth.samples[i].q, clean.samples[i].q);
    }
    CHECK(error_smooth < 0.6 * error_noisy);

    // A uniform rotation is (nearly) a fixed point: averaging along a great circle stays on it.
    const smd::Track still = smd::smooth_orientations(clean);
    for (std::size_t i = 0; i < still.size(); ++i) CHECK(rotation_angle(still.samples[i].q, clean.samples[i].q) < 1e-3);
}
