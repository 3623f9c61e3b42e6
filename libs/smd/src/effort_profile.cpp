// The Effort rendering law (thesis §2.1.2, §4.3): Time as a time warp of a movement's progress
// (minimum jerk when neutral, a front-loaded beta(3, 7) speed profile with an onset jerk impulse when
// Sudden, the minimum-snap bell when Sustained) and a duration factor; Weight as amplitude, speed
// bursts and the share of equi-affine parametrization; Space as the size of Indirect detours. The
// numbers are ours: the thesis describes the qualities, not a generator.
#include <smd/effort_profile.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace smd {

namespace {

constexpr double kSuddenDuration = 0.6;
constexpr double kSustainedDuration = 1.8;
constexpr double kStrongAmplitude = 1.35;
constexpr double kLightAmplitude = 0.7;
constexpr double kMaxBurstDepth = 0.6;
constexpr double kIndirectDeviation = 0.25;

double clamp_unit(double value) noexcept { return std::isfinite(value) ? std::clamp(value, -1.0, 1.0) : 0.0; }
double clamp01(double value) noexcept { return std::isfinite(value) ? std::clamp(value, 0.0, 1.0) : 0.0; }

double minimum_jerk(double u) noexcept { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }
double minimum_jerk_rate(double u) noexcept { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }

// Regularized incomplete beta I_u(3, 7): speed 252 u² (1 − u)^6.
double sudden(double u) noexcept {
    const double r = 1.0 - u;
    const double r7 = r * r * r * r * r * r * r;
    return 1.0 - r7 * (r * r + 9.0 * u * r + 36.0 * u * u);
}
double sudden_rate(double u) noexcept {
    const double r = 1.0 - u;
    const double r3 = r * r * r;
    return 252.0 * u * u * r3 * r3;
}

// Minimum snap: speed 140 u³ (1 − u)³.
double sustained(double u) noexcept { return u * u * u * u * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u))); }
double sustained_rate(double u) noexcept {
    const double a = u * (1.0 - u);
    return 140.0 * a * a * a;
}

} // namespace

EffortRendering effort_rendering(const Effort& effort) {
    EffortRendering r;
    r.space = clamp_unit(effort.space.value_or(0.0));
    r.time = clamp_unit(effort.time.value_or(0.0));
    r.weight = clamp_unit(effort.weight.value_or(0.0));
    r.duration_factor = r.time >= 0.0 ? std::pow(kSuddenDuration, r.time) : std::pow(kSustainedDuration, -r.time);
    r.amplitude_scale = r.weight >= 0.0 ? std::pow(kStrongAmplitude, r.weight) : std::pow(kLightAmplitude, -r.weight);
    r.speed_nonuniformity = kMaxBurstDepth * std::max(0.0, r.weight);
    r.equi_affine_share = (1.0 - r.weight) / 2.0;
    r.deviation = kIndirectDeviation * (1.0 - r.space) / 2.0;
    return r;
}

double time_progress(double time, double u) noexcept {
    const double t = clamp_unit(time);
    u = clamp01(u);
    const double extreme = t >= 0.0 ? sudden(u) : sustained(u);
    const double s = (1.0 - std::abs(t)) * minimum_jerk(u) + std::abs(t) * extreme;
    return std::clamp(s, 0.0, 1.0);
}

double time_progress_rate(double time, double u) noexcept {
    const double t = clamp_unit(time);
    u = clamp01(u);
    const double extreme = t >= 0.0 ? sudden_rate(u) : sustained_rate(u);
    return (1.0 - std::abs(t)) * minimum_jerk_rate(u) + std::abs(t) * extreme;
}

double burst_progress(double depth, int bursts, double s) noexcept {
    s = clamp01(s);
    const double w = std::isfinite(depth) ? std::clamp(depth, 0.0, 0.99) : 0.0;
    if (w == 0.0 || bursts <= 0) return s;
    const double omega = 2.0 * std::numbers::pi * static_cast<double>(bursts);
    return std::clamp(s - w / omega * std::sin(omega * s), 0.0, 1.0);
}

double effort_progress(const EffortRendering& rendering, double u) noexcept {
    return burst_progress(rendering.speed_nonuniformity, rendering.speed_bursts, time_progress(rendering.time, u));
}

double effort_progress(const Effort& effort, double u) { return effort_progress(effort_rendering(effort), u); }

} // namespace smd
