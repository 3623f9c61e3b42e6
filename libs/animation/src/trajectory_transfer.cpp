#include <smd/animation/trajectory_transfer.hpp>

#include "operators_internal.hpp"

#include <smd/error.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace smd::animation {

double heading_of(const glm::dvec3& d) { return std::atan2(d.x, d.z); }

namespace {

double horizontal_length(const glm::dvec3& d) { return std::hypot(d.x, d.z); }

// The sample index whose time is nearest t within [lo, hi] (times increase).
std::size_t sample_near(const Track& track, double t, std::size_t lo, std::size_t hi) {
    const auto begin = track.samples.begin() + static_cast<std::ptrdiff_t>(lo);
    const auto end = track.samples.begin() + static_cast<std::ptrdiff_t>(hi) + 1;
    auto it = std::lower_bound(begin, end, t, [](const Sample& s, double x) { return s.t < x; });
    if (it == end) return hi;
    std::size_t i = static_cast<std::size_t>(it - track.samples.begin());
    if (i > lo && t - track.samples[i - 1].t < track.samples[i].t - t) --i;
    return i;
}

} // namespace

TransferredTrajectory transfer_trajectory(const Track& track, std::span<const PathSegment> segments,
                                          const Ground& ground, const TrajectoryParams& params) {
    const std::size_t n = track.size();
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const PathSegment& s = segments[k];
        if (s.first > s.last || s.last >= n)
            throw Error("track '" + track.id + "': segment " + std::to_string(k + 1) + " covers samples " +
                        std::to_string(s.first) + "–" + std::to_string(s.last) + " but the track has " +
                        std::to_string(n));
        if (k > 0 && s.first < segments[k - 1].last)
            throw Error("track '" + track.id + "': segment " + std::to_string(k + 1) + " starts at sample " +
                        std::to_string(s.first) + ", before the previous one ends (" +
                        std::to_string(segments[k - 1].last) + ")");
    }
    TransferredTrajectory out;
    out.points.resize(n);
    out.lift.assign(n, 0.0);
    out.yaw.assign(n, 0.0);
    out.apex.assign(segments.size(), 0.0);
    if (n == 0) return out;

    // Pass 1: the doodle shifted by the running offset of the in-place actions before it, projected.
    // With absorb_offset a travelling segment takes the offset back over its course (linearly in
    // time), so that the character ends it where the doodle does.
    std::vector<glm::dvec3> offsets(n, glm::dvec3(0.0));
    {
        glm::dvec3 offset(0.0);
        std::size_t i = 0;
        for (const PathSegment& s : segments) {
            for (; i < s.first; ++i)
                offsets[i] = offset;
            const bool absorbs = params.absorb_offset && !s.in_place && !s.jumping && !s.straight &&
                                 s.last > s.first && offset != glm::dvec3(0.0);
            const double t0 = track.samples[s.first].t, t1 = track.samples[s.last].t;
            for (; i <= s.last; ++i)
                offsets[i] = absorbs && t1 > t0 ? offset * (1.0 - (track.samples[i].t - t0) / (t1 - t0)) : offset;
            if (absorbs) offset = glm::dvec3(0.0);
            if (s.in_place && s.keep_offset) {
                const glm::dvec3 d = track.samples[s.last].p - track.samples[s.first].p;
                offset += glm::dvec3(d.x, 0.0, d.z);
            }
        }
        for (; i < n; ++i)
            offsets[i] = offset;
    }
    std::vector<bool> hit(n, false);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 q = track.samples[i].p - offsets[i];
        if (const auto p = ground.project(q)) {
            out.points[i] = *p;
            hit[i] = true;
        } else {
            out.points[i] = q;
            ++out.missed;
        }
        ++out.projected;
    }
    // Misses keep the previous projected height (leading misses the first projected one's).
    if (out.missed > 0 && out.missed < n) {
        double y = 0.0;
        for (std::size_t i = 0; i < n; ++i)
            if (hit[i]) {
                y = out.points[i].y;
                break;
            }
        for (std::size_t i = 0; i < n; ++i) {
            if (hit[i])
                y = out.points[i].y;
            else
                out.points[i].y = y;
        }
    }

    // Pass 2: travelling paths smoothed; in-place actions merged into their first point; jumps
    // beautified and retimed.
    std::vector<glm::dvec3> smoothed;
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const PathSegment& s = segments[k];
        if (s.straight) {
            const glm::dvec3 a = s.first > 0 ? out.points[s.first - 1] : out.points[s.first];
            const glm::dvec3 b = out.points[s.last];
            const double t0 = s.first > 0 ? track.samples[s.first - 1].t : track.samples[s.first].t;
            const double t1 = track.samples[s.last].t;
            for (std::size_t i = s.first; i <= s.last; ++i) {
                const double w = t1 > t0 ? std::clamp((track.samples[i].t - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
                out.points[i] = a + (b - a) * detail::smoothstep(w);
            }
            continue;
        }
        if (!s.in_place && !s.jumping && params.path_smoothing > 0.0 && s.last > s.first + 1) {
            // A centred moving average whose half-width shrinks near the ends (which stay fixed),
            // computed on prefix sums.
            std::vector<glm::dvec3> prefix(s.last - s.first + 2, glm::dvec3(0.0));
            for (std::size_t i = s.first; i <= s.last; ++i)
                prefix[i - s.first + 1] = prefix[i - s.first] + out.points[i];
            smoothed.assign(s.last - s.first + 1, glm::dvec3(0.0));
            for (std::size_t i = s.first; i <= s.last; ++i) {
                const double t = track.samples[i].t;
                const std::size_t lo = sample_near(track, t - params.path_smoothing, s.first, s.last);
                const std::size_t hi = sample_near(track, t + params.path_smoothing, s.first, s.last);
                const std::size_t r = std::min({i - lo, hi - i, i - s.first, s.last - i});
                smoothed[i - s.first] =
                    (prefix[i + r - s.first + 1] - prefix[i - r - s.first]) / double(2 * r + 1);
            }
            std::copy(smoothed.begin(), smoothed.end(), out.points.begin() + static_cast<std::ptrdiff_t>(s.first));
            continue;
        }
        if (s.in_place) {
            for (std::size_t i = s.first + 1; i <= s.last; ++i)
                out.points[i] = out.points[s.first];
            continue;
        }
        if (!s.jumping || s.last == s.first) continue;
        const glm::dvec3 a = out.points[s.first], b = out.points[s.last];
        const double d = glm::length(b - a);
        const double seg_t0 = track.samples[s.first].t, seg_t1 = track.samples[s.last].t;
        double t0 = std::isfinite(s.travel_t0) ? std::clamp(s.travel_t0, seg_t0, seg_t1) : seg_t0;
        double t1 = std::isfinite(s.travel_t1) ? std::clamp(s.travel_t1, t0, seg_t1) : seg_t1;
        if (!(t1 > t0)) {
            t0 = seg_t0;
            t1 = seg_t1;
        }
        // The apex above the chord's middle: α‖e − s‖/4, or the doodle's own height above its start.
        double apex = params.alpha * d / 4.0;
        if (params.apex == JumpApex::doodle) {
            double top = track.samples[s.first].p.y;
            for (std::size_t i = s.first; i <= s.last; ++i)
                top = std::max(top, track.samples[i].p.y);
            apex = std::max(0.0, (top - track.samples[s.first].p.y) - (b.y - a.y) / 2.0);
        }
        out.apex[k] = apex;
        for (std::size_t i = s.first; i <= s.last; ++i) {
            const double w = std::clamp((track.samples[i].t - t0) / (t1 - t0), 0.0, 1.0);
            const double h01 = w * w * (3.0 - 2.0 * w);
            out.points[i] = a + (b - a) * h01;
            out.lift[i] = 4.0 * apex * (w - w * w);
        }
    }

    // Facing.
    std::vector<bool> known(n, false);
    auto set = [&](std::size_t i, double yaw) {
        out.yaw[i] = yaw;
        known[i] = true;
    };
    auto travel_yaw = [](const PathSegment& s) {
        return horizontal_length(s.travel) > 1e-9 ? heading_of(s.travel) : 0.0;
    };
    if (params.facing == Facing::prop) {
        for (std::size_t i = 0; i < n; ++i) {
            const glm::dvec3 forward = track.samples[i].q * glm::dvec3(0.0, 0.0, 1.0);
            if (horizontal_length(forward) > 0.2) set(i, heading_of(forward));
        }
    } else {
        for (const PathSegment& s : segments) {
            if (s.in_place) continue;
            if (s.jumping) {
                const glm::dvec3 d = out.points[s.last] - out.points[s.first];
                if (horizontal_length(d) >= params.min_direction)
                    for (std::size_t i = s.first; i <= s.last; ++i)
                        set(i, heading_of(d) - travel_yaw(s));
                continue;
            }
            for (std::size_t i = s.first; i <= s.last; ++i) {
                const double t = track.samples[i].t;
                const std::size_t lo = sample_near(track, t - params.tangent_window, s.first, s.last);
                const std::size_t hi = sample_near(track, t + params.tangent_window, s.first, s.last);
                const glm::dvec3 d = out.points[hi] - out.points[lo];
                if (horizontal_length(d) >= params.min_direction) set(i, heading_of(d) - travel_yaw(s));
            }
        }
    }
    // Holds: unknown samples keep the previous heading (leading ones the first known one), unwrapped.
    std::size_t first_known = n;
    for (std::size_t i = 0; i < n; ++i)
        if (known[i]) {
            first_known = i;
            break;
        }
    double previous = first_known < n ? out.yaw[first_known] : 0.0;
    constexpr double two_pi = 2.0 * std::numbers::pi;
    for (std::size_t i = 0; i < n; ++i) {
        if (!known[i]) {
            out.yaw[i] = previous;
            continue;
        }
        double y = out.yaw[i];
        y -= two_pi * std::round((y - previous) / two_pi);
        out.yaw[i] = y;
        previous = y;
    }
    return out;
}

} // namespace smd::animation
