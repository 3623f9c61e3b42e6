// The Effort rendering law (effort_profile.hpp): s(u) is a monotone progress with s(0) = 0 and
// s(1) = 1 for any Effort; Sudden is front-loaded with an onset impulse, Sustained a symmetric bell
// with none; the Weight and Space numbers move the way thesis §4.3 says and interpolate.
#include "test_support.hpp"

#include <smd/effort_profile.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace {

using smd::test::effort;

} // namespace

TEST_CASE("effort profile: s(u) is monotone from 0 to 1 for random efforts", "[effort-profile]") {
    std::mt19937_64 rng(20261215);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < 300; ++k) {
        smd::Effort e;
        if (k % 4 != 0) e.time = unit(rng);
        if (k % 3 != 0) e.weight = unit(rng);
        if (k % 5 != 0) e.space = unit(rng);
        if (k == 1) e.time = 1.0, e.weight = 1.0;
        if (k == 2) e.time = -1.0, e.weight = -1.0;
        INFO("effort " << e.space.value_or(0) << " " << e.time.value_or(0) << " " << e.weight.value_or(0));
        CHECK(smd::effort_progress(e, 0.0) == Approx(0.0).margin(1e-15));
        CHECK(smd::effort_progress(e, 1.0) == Approx(1.0).margin(1e-12));
        double previous = 0.0;
        for (int i = 0; i <= 1000; ++i) {
            const double s = smd::effort_progress(e, i / 1000.0);
            CHECK(s >= previous);
            CHECK(s <= 1.0);
            previous = s;
        }
        // Outside [0, 1] it holds its ends.
        CHECK(smd::effort_progress(e, -0.5) == Approx(0.0).margin(1e-15));
        CHECK(smd::effort_progress(e, 1.5) == Approx(1.0).margin(1e-12));
    }
}

TEST_CASE("effort profile: Time shapes the speed and the duration", "[effort-profile]") {
    // Neutral is minimum jerk.
    for (double u = 0.0; u <= 1.0; u += 0.05)
        CHECK(smd::time_progress(0.0, u) == Approx(10 * u * u * u - 15 * u * u * u * u + 6 * u * u * u * u * u));
    // Sudden is front-loaded, Sustained symmetric.
    CHECK(smd::time_progress(1.0, 0.3) > 0.5);
    CHECK(smd::time_progress(-1.0, 0.3) < smd::time_progress(0.0, 0.3));
    for (double u = 0.0; u <= 1.0; u += 0.05) {
        CHECK(smd::time_progress(-1.0, u) + smd::time_progress(-1.0, 1.0 - u) == Approx(1.0));
        CHECK(smd::time_progress_rate(-1.0, u) >= 0.0);
        CHECK(smd::time_progress_rate(1.0, u) >= 0.0);
    }
    // The rate is the derivative of the progress (central differences), and its mean is 1.
    for (const double t : {-1.0, -0.4, 0.0, 0.7, 1.0}) {
        double mean = 0.0;
        for (int i = 0; i < 1000; ++i) {
            const double u = (i + 0.5) / 1000.0;
            mean += smd::time_progress_rate(t, u) / 1000.0;
            const double h = 1e-6;
            CHECK(smd::time_progress_rate(t, u) ==
                  Approx((smd::time_progress(t, u + h) - smd::time_progress(t, u - h)) / (2 * h)).margin(1e-5));
        }
        CHECK(mean == Approx(1.0).margin(1e-6));
    }
    // Onset jerk (the second derivative of the speed at u = 0): Sudden's impulse 504, minimum jerk's
    // 60, Sustained's 0 — no impulse.
    const double h = 1e-3;
    const auto onset_jerk = [&](double t) { return 2.0 * smd::time_progress_rate(t, h) / (h * h); };
    CHECK(onset_jerk(1.0) == Approx(504.0).epsilon(0.01));
    CHECK(onset_jerk(0.0) == Approx(60.0).epsilon(0.01));
    CHECK(onset_jerk(-1.0) < 0.5); // 280 h
    CHECK(onset_jerk(0.5) == Approx(282.0).epsilon(0.01));
    // Peak speed early for Sudden (u = 1/4), mid for Sustained.
    CHECK(smd::time_progress_rate(1.0, 0.25) > smd::time_progress_rate(1.0, 0.2));
    CHECK(smd::time_progress_rate(1.0, 0.25) > smd::time_progress_rate(1.0, 0.3));
    CHECK(smd::time_progress(1.0, 0.5) > 0.9);
    CHECK(smd::time_progress_rate(-1.0, 0.5) == Approx(140.0 / 64.0));
    // Duration: Sudden shorter, Sustained longer, monotone in between.
    double previous = 1e9;
    for (double t = -1.0; t <= 1.0; t += 0.25) {
        const double f = smd::effort_rendering(effort(0, t, 0)).duration_factor;
        CHECK(f < previous);
        previous = f;
    }
    CHECK(smd::effort_rendering(effort(0, 1, 0)).duration_factor == Approx(0.6));
    CHECK(smd::effort_rendering(effort(0, -1, 0)).duration_factor == Approx(1.8));
    CHECK(smd::effort_rendering({}).duration_factor == 1.0);
}

TEST_CASE("effort profile: Weight sets amplitude and bursts, Space sets the detours", "[effort-profile]") {
    const smd::EffortRendering light = smd::effort_rendering(effort(0, 0, -1));
    const smd::EffortRendering neutral = smd::effort_rendering({});
    const smd::EffortRendering strong = smd::effort_rendering(effort(0, 0, 1));
    CHECK(light.amplitude_scale < neutral.amplitude_scale);
    CHECK(neutral.amplitude_scale < strong.amplitude_scale);
    CHECK(light.speed_nonuniformity == 0.0);
    CHECK(neutral.speed_nonuniformity == 0.0);
    CHECK(strong.speed_nonuniformity > 0.3);
    CHECK(light.equi_affine_share == 1.0);
    CHECK(strong.equi_affine_share == 0.0);
    CHECK(smd::effort_rendering(effort(0, 0, 0.5)).amplitude_scale > 1.0);
    CHECK(smd::effort_rendering(effort(0, 0, 0.5)).amplitude_scale < strong.amplitude_scale);
    // Bursts: speed × (1 − w cos 2πks), so the progress' rate swings between 1 − w and 1 + w.
    double lo = 1e9, hi = 0.0;
    for (int i = 0; i < 3000; ++i) {
        const double s = i / 3000.0, ds = 1e-6;
        const double rate = (smd::burst_progress(0.4, 3, s + ds) - smd::burst_progress(0.4, 3, s)) / ds;
        lo = std::min(lo, rate);
        hi = std::max(hi, rate);
    }
    CHECK(lo == Approx(0.6).margin(1e-3));
    CHECK(hi == Approx(1.4).margin(1e-3));
    CHECK(smd::burst_progress(0.0, 3, 0.37) == 0.37);
    // Space: Direct goes straight, Indirect detours, linear in between.
    CHECK(smd::effort_rendering(effort(1, 0, 0)).deviation == 0.0);
    CHECK(smd::effort_rendering(effort(-1, 0, 0)).deviation > smd::effort_rendering({}).deviation);
    CHECK(smd::effort_rendering(effort(-0.5, 0, 0)).deviation ==
          Approx(0.5 * (smd::effort_rendering(effort(-1, 0, 0)).deviation + smd::effort_rendering({}).deviation)));
    // Out-of-range values are clamped; absent is neutral.
    CHECK(smd::effort_rendering(effort(-3, 5, 2)).time == 1.0);
    CHECK(smd::effort_rendering(effort(-3, 5, 2)).space == -1.0);
    CHECK(smd::effort_rendering({}).time == 0.0);
}
