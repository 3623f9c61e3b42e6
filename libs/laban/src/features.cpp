// Laban Effort features, thesis §4.3 and §4.4.1: the 25 per-sample signals of a trajectory (world
// Euclidean norms, equi-affine speed and acceleration, curvature, torsion, and the prop-frame
// velocities with their two derivatives) and the 50 per-segment statistics (mean, standard deviation)
// of the naive Bayes classifier. The differential geometry itself is smd::compute_kinematics; this file
// chooses, orders and names it (features.hpp says how the 50 are counted).
#include <smd/laban/features.hpp>

#include <smd/error.hpp>
#include <smd/kinematics.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace smd::laban {
namespace {

constexpr std::array<const char*, 3> kEuclideanNames = {"speed", "accel", "jerk"};
constexpr std::array<const char*, 4> kEquiAffineNames = {"equi_affine_speed", "equi_affine_accel", "curvature",
                                                         "torsion"};
constexpr std::array<const char*, 6> kLocalQuantities = {"local_speed",         "local_accel",
                                                         "local_jerk",          "local_angular_speed",
                                                         "local_angular_accel", "local_angular_jerk"};
constexpr std::array<const char*, 3> kAxes = {"left", "up", "front"}; // prop frame +X, +Y, +Z

std::size_t signal_count(unsigned sets) {
    std::size_t n = 0;
    if (sets & kEuclidean) n += kEuclideanNames.size();
    if (sets & kEquiAffine) n += kEquiAffineNames.size();
    if (sets & kMovingFrame) n += kLocalQuantities.size() * kAxes.size();
    return n;
}

void check_sets(unsigned sets) {
    if ((sets & kAllFeatures) == 0 || (sets & ~static_cast<unsigned>(kAllFeatures | kPerSize | kLogStatistics)) != 0)
        throw Error("feature sets: " + std::to_string(sets) +
                    " is not a union of euclidean, equi-affine, moving-frame (with per-size or not)");
}

double norm6(const glm::dvec3& linear, const glm::dvec3& angular) {
    return std::sqrt(glm::dot(linear, linear) + glm::dot(angular, angular));
}

double finite_or_zero(double x) { return std::isfinite(x) ? x : 0.0; }

} // namespace

unsigned parse_feature_sets(std::string_view text) {
    unsigned sets = 0;
    std::size_t begin = 0;
    while (begin <= text.size()) {
        const std::size_t end = std::min(text.find('+', begin), text.size());
        const std::string_view part = text.substr(begin, end - begin);
        unsigned bit = 0;
        if (part == "all")
            bit = kAllFeatures;
        else if (part == "euclidean")
            bit = kEuclidean;
        else if (part == "equi-affine")
            bit = kEquiAffine;
        else if (part == "moving-frame")
            bit = kMovingFrame;
        else if (part == "per-size")
            bit = kPerSize;
        else if (part == "log")
            bit = kLogStatistics;
        else
            throw Error("feature sets '" + std::string(text) + "': unknown set '" + std::string(part) +
                        "' (use euclidean, equi-affine, moving-frame joined by '+', or all; '+per-size' to "
                        "normalize them by the segment's size, '+log' to add the statistics' logarithms)");
        sets |= bit;
        begin = end + 1;
    }
    if ((sets & kAllFeatures) == 0)
        throw Error("feature sets '" + std::string(text) + "': per-size and log are rules on feature sets, name some");
    return sets;
}

std::string format_feature_sets(unsigned sets) {
    check_sets(sets);
    std::string out;
    auto add = [&](unsigned bit, const char* name) {
        if (!(sets & bit)) return;
        if (!out.empty()) out += '+';
        out += name;
    };
    add(kEuclidean, "euclidean");
    add(kEquiAffine, "equi-affine");
    add(kMovingFrame, "moving-frame");
    add(kPerSize, "per-size");
    add(kLogStatistics, "log");
    return out;
}

std::vector<std::string> signal_names(unsigned sets) {
    check_sets(sets);
    std::vector<std::string> names;
    names.reserve(signal_count(sets));
    if (sets & kEuclidean)
        for (const char* n : kEuclideanNames) names.emplace_back(n);
    if (sets & kEquiAffine)
        for (const char* n : kEquiAffineNames) names.emplace_back(n);
    if (sets & kMovingFrame)
        for (const char* q : kLocalQuantities)
            for (const char* a : kAxes) names.push_back(std::string(q) + "_" + a);
    return names;
}

Sequence feature_sequence(const Track& track, std::size_t first, std::size_t last, unsigned sets) {
    check_sets(sets);
    const std::string where = "track '" + track.id + "'";
    if (track.size() < 2)
        throw Error(Location{"", {}, {}, where}, "Laban features need at least 2 samples, the track has " +
                                                     std::to_string(track.size()));
    if (first > last || last >= track.size())
        throw Error(Location{"", {}, {}, where}, "sample range [" + std::to_string(first) + ", " +
                                                     std::to_string(last) + "] is not inside the track's " +
                                                     std::to_string(track.size()) + " samples");
    // Derivatives of the segment and a margin: each level of differences reaches one sample further,
    // and the deepest signal (A_a, the derivative of V_a, which needs the jerk) is four levels down,
    // so beyond kDerivativeMargin the track cannot change the segment's values.
    const std::size_t w0 = first > kDerivativeMargin ? first - kDerivativeMargin : 0;
    const std::size_t w1 = std::min(track.size() - 1, last + kDerivativeMargin);
    for (std::size_t i = w0; i <= w1; ++i) {
        const Sample& s = track.samples[i];
        const bool finite = std::isfinite(s.t) && std::isfinite(s.p.x) && std::isfinite(s.p.y) &&
                            std::isfinite(s.p.z) && std::isfinite(s.q.w) && std::isfinite(s.q.x) &&
                            std::isfinite(s.q.y) && std::isfinite(s.q.z);
        const bool increasing = i == w0 || s.t > track.samples[i - 1].t;
        if (!finite || !increasing)
            throw Error(Location{"", {}, {}, where + ", sample " + std::to_string(i)},
                        finite ? "time does not increase" : "a value is not finite");
    }
    Track window;
    window.id = track.id;
    window.samples.assign(track.samples.begin() + static_cast<std::ptrdiff_t>(w0),
                          track.samples.begin() + static_cast<std::ptrdiff_t>(w1) + 1);
    const Kinematics k = compute_kinematics(window);
    first -= w0;
    last -= w0;
    const std::vector<glm::dvec3> local_angular_accel = differentiate(k.t, k.local_angular_velocity);
    const std::vector<glm::dvec3> local_angular_jerk = differentiate(k.t, local_angular_accel);

    // κ and τ divide by powers of the speed: where the prop is (nearly) still they are the tremor's,
    // thousands of times the motion's, and would swamp the segment's statistics and the HMMs'
    // Gaussians. They are taken as 0 below kStillFraction of the segment's 90th-percentile speed.
    std::vector<double> speeds;
    speeds.reserve(last - first + 1);
    for (std::size_t i = first; i <= last; ++i) speeds.push_back(glm::length(k.velocity[i]));
    std::vector<double> sorted = speeds;
    const std::size_t p90 = std::min(sorted.size() - 1, static_cast<std::size_t>(0.9 * static_cast<double>(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(p90), sorted.end());
    const double still = std::max(kStillFloorMps, kStillFraction * sorted[p90]);
    // The segment's size (kPerSize): its positions' radius of gyration.
    double size = 1.0;
    if (sets & kPerSize) {
        glm::dvec3 mean(0.0);
        for (std::size_t i = first; i <= last; ++i) mean += window.samples[i].p;
        mean /= static_cast<double>(last - first + 1);
        double spread = 0.0;
        for (std::size_t i = first; i <= last; ++i) {
            const glm::dvec3 d = window.samples[i].p - mean;
            spread += glm::dot(d, d);
        }
        size = std::max(0.01, std::sqrt(spread / static_cast<double>(last - first + 1)));
    }
    const double per_length = 1.0 / size, per_root_length = 1.0 / std::sqrt(size);

    Sequence out;
    out.dimension = signal_count(sets);
    out.frames = last - first + 1;
    out.values.reserve(out.frames * out.dimension);
    for (std::size_t i = first; i <= last; ++i) {
        auto push = [&](double x) { out.values.push_back(finite_or_zero(x)); };
        auto push3 = [&](const glm::dvec3& v) {
            push(v.x);
            push(v.y);
            push(v.z);
        };
        if (sets & kEuclidean) {
            push(norm6(k.velocity[i] * per_length, k.angular_velocity[i]));
            push(norm6(k.acceleration[i] * per_length, k.angular_acceleration[i]));
            push(norm6(k.jerk[i] * per_length, k.angular_jerk[i]));
        }
        if (sets & kEquiAffine) {
            push(k.equi_affine_speed[i] * per_root_length);
            push(k.equi_affine_acceleration[i] * per_root_length);
            const bool moving = speeds[i - first] >= still;
            push(moving ? k.curvature[i] * size : 0.0);
            push(moving ? k.torsion[i] * size : 0.0);
        }
        if (sets & kMovingFrame) {
            push3(k.local_velocity[i] * per_length);
            push3(k.local_acceleration[i] * per_length);
            push3(k.local_jerk[i] * per_length);
            push3(k.local_angular_velocity[i]);
            push3(local_angular_accel[i]);
            push3(local_angular_jerk[i]);
        }
    }
    return out;
}

Sequence feature_sequence(const Track& track, unsigned sets) {
    if (track.empty())
        throw Error(Location{"", {}, {}, "track '" + track.id + "'"}, "Laban features of an empty track");
    return feature_sequence(track, 0, track.size() - 1, sets);
}

std::vector<std::string> statistic_names(unsigned sets) {
    std::vector<std::string> out;
    for (const std::string& s : signal_names(sets)) {
        out.push_back(s + "_mean");
        out.push_back(s + "_std");
    }
    if (sets & kLogStatistics) {
        const std::size_t n = out.size();
        for (std::size_t k = 0; k < n; ++k)
            out.push_back("log_abs_" + out[k]);
    }
    return out;
}

const std::vector<std::string>& statistic_names() {
    static const std::vector<std::string> names = statistic_names(kAllFeatures);
    return names;
}

std::vector<double> segment_statistics(const Track& track, std::size_t first, std::size_t last, unsigned sets) {
    const Sequence seq = feature_sequence(track, first, last, sets);
    std::vector<double> stats;
    stats.reserve((sets & kLogStatistics ? 4 : 2) * seq.dimension);
    const double n = static_cast<double>(seq.frames);
    for (std::size_t d = 0; d < seq.dimension; ++d) {
        double mean = 0.0;
        for (std::size_t t = 0; t < seq.frames; ++t) mean += seq.at(t, d);
        mean /= n;
        double var = 0.0;
        for (std::size_t t = 0; t < seq.frames; ++t) {
            const double e = seq.at(t, d) - mean;
            var += e * e;
        }
        stats.push_back(mean);
        stats.push_back(std::sqrt(var / n));
    }
    if (sets & kLogStatistics) {
        const std::size_t count = stats.size();
        for (std::size_t k = 0; k < count; ++k)
            stats.push_back(std::log(std::abs(stats[k]) + 1e-6));
    }
    return stats;
}

std::vector<double> segment_statistics(const Track& track) {
    if (track.empty())
        throw Error(Location{"", {}, {}, "track '" + track.id + "'"}, "Laban features of an empty track");
    return segment_statistics(track, 0, track.size() - 1);
}

} // namespace smd::laban
