// Ramer–Douglas–Peucker keyframe reduction (§5.3.2's alternative to extreme poses) on a curve of
// points of any dimension, with the synchronous (same-time) error of a keyframe reduction; and the
// pose curve of a clip it runs on.
#include "stages_internal.hpp"

#include <smd/animation/pose.hpp>
#include <smd/animation/stages.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace smd::animation {

namespace {

struct Split {
    double error = -1.0; // synchronous distance (curve units)
    double rank = -1.0;  // error in units of the tie quantum: equal ranks are ties
    std::size_t index = 0;
};

// Errors closer than this fraction of the curve's extent are ties, won by the earlier point, so
// that symmetric curves (exact ties broken only by rounding) give the same keys in any frame.
constexpr double kTieFraction = 1e-9;

double tie_quantum(std::span<const double> curve, std::size_t d) {
    double extent = 0.0;
    for (std::size_t i = 1; i * d < curve.size(); ++i) {
        double squared = 0.0;
        for (std::size_t c = 0; c < d; ++c)
            squared += (curve[i * d + c] - curve[c]) * (curve[i * d + c] - curve[c]);
        extent = std::max(extent, squared);
    }
    return kTieFraction * std::sqrt(extent);
}

// The point of (a, b) farthest from the linear interpolation of a and b at its time.
Split farthest(std::span<const double> curve, std::size_t d, std::size_t a, std::size_t b, double quantum) {
    Split best;
    const double span = double(b - a);
    for (std::size_t i = a + 1; i < b; ++i) {
        const double u = double(i - a) / span;
        double squared = 0.0;
        for (std::size_t c = 0; c < d; ++c) {
            const double pa = curve[a * d + c], pb = curve[b * d + c];
            const double diff = curve[i * d + c] - (pa + u * (pb - pa));
            squared += diff * diff;
        }
        const double error = std::sqrt(squared);
        const double rank = quantum > 0.0 ? std::floor(error / quantum) : error;
        if (rank > best.rank) best = {error, rank, i};
    }
    return best;
}

std::size_t point_count(std::span<const double> curve, std::size_t dimension) {
    return dimension == 0 ? 0 : curve.size() / dimension;
}

} // namespace

std::vector<std::size_t> rdp_keyframes(std::span<const double> curve, std::size_t dimension, double epsilon) {
    const std::size_t n = point_count(curve, dimension);
    if (n == 0) return {};
    if (n == 1) return {0};
    std::vector<bool> keep(n, false);
    keep.front() = keep.back() = true;
    const double quantum = tie_quantum(curve, dimension);
    std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
    while (!stack.empty()) {
        const auto [a, b] = stack.back();
        stack.pop_back();
        if (b - a < 2) continue;
        const Split split = farthest(curve, dimension, a, b, quantum);
        if (split.error <= epsilon) continue;
        keep[split.index] = true;
        stack.emplace_back(a, split.index);
        stack.emplace_back(split.index, b);
    }
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < n; ++i)
        if (keep[i]) out.push_back(i);
    return out;
}

std::vector<std::size_t> rdp_top_keyframes(std::span<const double> curve, std::size_t dimension,
                                           std::size_t interior_keys, double min_error) {
    const std::size_t n = point_count(curve, dimension);
    if (n == 0) return {};
    if (n == 1) return {0};
    struct Candidate {
        double rank;
        std::size_t index, a, b;
        // Largest error first; on ties the earlier point.
        bool operator<(const Candidate& other) const {
            return rank != other.rank ? rank < other.rank : index > other.index;
        }
    };
    const double quantum = tie_quantum(curve, dimension);
    std::priority_queue<Candidate> queue;
    auto consider = [&](std::size_t a, std::size_t b) {
        if (b - a < 2) return;
        const Split split = farthest(curve, dimension, a, b, quantum);
        if (split.error > min_error) queue.push({split.rank, split.index, a, b});
    };
    std::vector<std::size_t> out{0, n - 1};
    consider(0, n - 1);
    while (out.size() < interior_keys + 2 && !queue.empty()) {
        const Candidate best = queue.top();
        queue.pop();
        out.push_back(best.index);
        consider(best.a, best.index);
        consider(best.index, best.b);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<double> detail::pose_curve_of(const std::vector<glm::dvec3>& positions, std::size_t joints) {
    const double scale = joints == 0 ? 1.0 : 1.0 / std::sqrt(double(joints));
    std::vector<double> out;
    out.reserve(positions.size() * 3);
    for (const glm::dvec3& p : positions) {
        out.push_back(p.x * scale);
        out.push_back(p.y * scale);
        out.push_back(p.z * scale);
    }
    return out;
}


std::vector<double> pose_curve(const Clip& clip, const Skeleton& skeleton) {
    return detail::pose_curve_of(world_joint_positions(clip, skeleton), clip.joint_count());
}

} // namespace smd::animation
