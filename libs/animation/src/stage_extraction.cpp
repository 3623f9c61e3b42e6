// Animation stages: thesis §2.1.2 (Fig. 2.2, the five stages in order) and §5.3.2 "Extracting
// Animation Stages": an extreme pose ends each stage, where speed and acceleration both vanish
// [Bishko 2014]; candidates are simultaneous speed and acceleration minima slower than
// s = min_speed · (1 + p), p = 0.15; with two poses the direction of motion decides between
// (anticipation, execution) and (execution, follow-through). Also the Ramer–Douglas–Peucker
// keyframe reduction §5.3.2 proposes as the alternative, as a stage extraction (stage_rdp.cpp has
// the reduction itself, stages_io.cpp the smd-stages/1 file).
//
// Decisions: docs/decisions.md#532-extracting-animation-stages (travelling cycles: their bullet below);
// the full rules are in stages.hpp. Details:
// - Motion is measured on world joint positions (FK of every frame), per frame the mean over joints
//   of |v| and |a| by central differences at the clip's rate. Mean, not sum, so the threshold does
//   not depend on the joint count; positions, not rotations, so it is in metres and invariant to
//   any rigid motion of the whole clip.
// - s has a floor (10 % of the 90th-percentile speed, and 1 mm/s): the thesis's relative rule alone
//   keeps only the slowest pause when several pauses stop dead (min_speed ≈ 0).
// - "Simultaneous" minima: an acceleration local minimum within ±1 frame at 30 Hz (a fixed time,
//   so the result does not change with the rate); runs of candidates within 0.05 s are one pose;
//   poses within 0.05 s of the clip's ends are its first / last pose, not stage boundaries.
// - A held pose (a run of still frames, the pose keyed twice) is one extreme pose at the middle of
//   the hold. Speed and acceleration vanish together only there: a smooth spline through a single
//   key keeps moving (only the components that turn stop) and its acceleration peaks at the key.
// - More than 4 poses (the thesis labels those by hand): keep the 4 that reconstruct the clip best
//   by linear interpolation (Roberts et al. 2019's optimal keyframe selection, which §5.3.2 cites,
//   restricted to the extreme poses), which drops hesitations inside a stage. 3 poses: preparation is the stage
//   most often missing (it is "mental"), unless the direction rule puts the reversal later.
//   1 pose: the two-pose rule on its two segments. 0 poses: the clip is all execution.
// - A segment's "main direction" is its pose-space displacement (all joints' displacements
//   concatenated): a mean of joint displacements can cancel (two arms moving apart), the single
//   most-moving joint ignores the rest of the body; the concatenation weighs joints by how far they
//   move.
// - Travelling cycles: analyze_gait_stages (docs/decisions.md#travelling-cycles).
// - RDP runs on the same positions, concatenated per frame and scaled by 1/√J (errors are RMS joint
//   distances in metres), with the synchronous (same-time) error a keyframe reduction makes, not
//   the distance to the chord; the stage variant takes the 4 most significant splits greedily.

#include "stages_internal.hpp"

#include <smd/animation/operators.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>


#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

namespace smd::animation {

namespace {

// Shortest round-trip text of a number, for messages ("0.35", not "0.350000").
std::string number_text(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return {buffer.data(), result.ptr};
}

std::string clip_where(const std::string& clip) { return "clip '" + clip + "'"; }

std::size_t frames_for(double seconds, double rate_hz) {
    const double frames = std::round(seconds * rate_hz);
    return frames >= 1.0 ? static_cast<std::size_t>(frames) : 1;
}

double percentile(std::vector<double> values, double fraction) {
    if (values.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(fraction * double(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

bool local_minimum(const std::vector<double>& v, std::size_t f) {
    return f > 0 && f + 1 < v.size() && v[f] <= v[f - 1] && v[f] <= v[f + 1];
}

// Squared synchronous error of replacing frames (a, b) by the linear interpolation of frames a and b,
// summed over frames and joints.
double interpolation_error(const std::vector<glm::dvec3>& positions, std::size_t joints, std::size_t a, std::size_t b) {
    double sum = 0.0;
    for (std::size_t f = a + 1; f < b; ++f) {
        const double u = double(f - a) / double(b - a);
        for (std::size_t j = 0; j < joints; ++j) {
            const glm::dvec3 pa = positions[a * joints + j], pb = positions[b * joints + j];
            const glm::dvec3 d = positions[f * joints + j] - (pa + u * (pb - pa));
            sum += glm::dot(d, d);
        }
    }
    return sum;
}

// The `keep` poses (of more) whose piecewise-linear reconstruction of the clip, through the first
// frame, the kept poses and the last frame, has the least squared error: Roberts et al. 2019's
// optimal keyframe selection (cited by §5.3.2) restricted to the extreme poses, by dynamic
// programming over them. Ties go to the earlier poses.
std::vector<std::size_t> most_significant(const std::vector<std::size_t>& poses, std::size_t keep,
                                          const std::vector<glm::dvec3>& positions, std::size_t joints,
                                          std::size_t frame_count) {
    std::vector<std::size_t> nodes{0};
    nodes.insert(nodes.end(), poses.begin(), poses.end());
    nodes.push_back(frame_count - 1);
    const std::size_t m = nodes.size();
    std::vector<double> cost(m * m, 0.0);
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = i + 1; j < m; ++j)
            cost[i * m + j] = interpolation_error(positions, joints, nodes[i], nodes[j]);
    constexpr double inf = std::numeric_limits<double>::infinity();
    // best[r][i]: least error up to node i with node i the r-th kept pose; from[r][i]: its predecessor.
    std::vector<std::vector<double>> best(keep + 1, std::vector<double>(m, inf));
    std::vector<std::vector<std::size_t>> from(keep + 1, std::vector<std::size_t>(m, 0));
    best[0][0] = 0.0;
    for (std::size_t r = 1; r <= keep; ++r)
        for (std::size_t i = r; i + 1 < m; ++i)
            for (std::size_t h = r - 1; h < i; ++h)
                if (best[r - 1][h] + cost[h * m + i] < best[r][i]) {
                    best[r][i] = best[r - 1][h] + cost[h * m + i];
                    from[r][i] = h;
                }
    std::size_t last = keep;
    double total = inf;
    for (std::size_t i = keep; i + 1 < m; ++i)
        if (best[keep][i] + cost[i * m + m - 1] < total) {
            total = best[keep][i] + cost[i * m + m - 1];
            last = i;
        }
    std::vector<std::size_t> out(keep);
    for (std::size_t r = keep, i = last; r > 0; i = from[r][i], --r)
        out[r - 1] = nodes[i];
    return out;
}

// Cosine of the pose-space displacements of the segments [a, b] and [b, c] (frames); nullopt when
// either does not move.
std::optional<double> displacement_cosine(const std::vector<glm::dvec3>& positions, std::size_t joints, std::size_t a,
                                          std::size_t b, std::size_t c) {
    double dot = 0.0, n1 = 0.0, n2 = 0.0;
    for (std::size_t j = 0; j < joints; ++j) {
        const glm::dvec3 d1 = positions[b * joints + j] - positions[a * joints + j];
        const glm::dvec3 d2 = positions[c * joints + j] - positions[b * joints + j];
        dot += glm::dot(d1, d2);
        n1 += glm::dot(d1, d1);
        n2 += glm::dot(d2, d2);
    }
    constexpr double still = 1e-18; // (1e-9 m)²: a segment that does not move has no direction
    if (n1 <= still || n2 <= still) return std::nullopt;
    return dot / std::sqrt(n1 * n2);
}

// The labelling rules of stages.hpp on at most four boundary frames (increasing, interior).
Stages label(const Clip& clip, const std::vector<glm::dvec3>& positions, const std::vector<std::size_t>& frames,
             const StageExtractionParams& params) {
    const double duration = clip.duration();
    const std::size_t joints = clip.joint_count();
    const std::size_t last = clip.frame_count() == 0 ? 0 : clip.frame_count() - 1;
    std::vector<double> t;
    t.reserve(frames.size());
    for (const std::size_t f : frames)
        t.push_back(std::min(double(f) / clip.rate_hz, duration));
    // Segment i runs from boundary i−1 (or the first frame) to boundary i (or the last frame).
    auto boundary = [&](std::size_t i) { return i == 0 ? std::size_t{0} : i > frames.size() ? last : frames[i - 1]; };
    auto changes = [&](std::size_t first_segment) {
        const auto cosine = displacement_cosine(positions, joints, boundary(first_segment), boundary(first_segment + 1),
                                                boundary(first_segment + 2));
        return cosine.has_value() && *cosine < params.direction_change_cos;
    };
    Stages s;
    s.source = StageSource::computed;
    const double D = duration;
    switch (frames.size()) {
    case 0: s.ends = {0.0, 0.0, D, D, D}; break;
    case 1: s.ends = changes(0) ? std::array{0.0, t[0], D, D, D} : std::array{0.0, 0.0, t[0], D, D}; break;
    case 2: s.ends = changes(0) ? std::array{0.0, t[0], t[1], D, D} : std::array{0.0, 0.0, t[0], t[1], D}; break;
    case 3:
        s.ends =
            (changes(1) && !changes(0)) ? std::array{t[0], t[1], t[2], D, D} : std::array{0.0, t[0], t[1], t[2], D};
        break;
    default: s.ends = {t[0], t[1], t[2], t[3], D}; break;
    }
    return s;
}

} // namespace

Stages manual_stages(const KeyframeClip& clip) { return clip.stages; }

// --- Extraction --------------------------------------------------------------------------------

std::vector<glm::dvec3> world_joint_positions(const Clip& clip, const Skeleton& skeleton) {
    const std::size_t joints = skeleton.size();
    if (clip.joint_count() != joints)
        throw Error(Location{{}, {}, {}, clip_where(clip.name)}, "has " + std::to_string(clip.joint_count()) +
                                                                     " joints but skeleton '" + skeleton.name +
                                                                     "' has " + std::to_string(joints));
    std::vector<glm::dvec3> out(clip.frame_count() * joints);
    std::vector<glm::dmat4> world(joints);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(skeleton, clip.frame(f), world);
        for (std::size_t j = 0; j < joints; ++j)
            out[f * joints + j] = glm::dvec3(world[j][3]);
    }
    return out;
}

namespace {

MotionProfile profile_of(const std::vector<glm::dvec3>& p, std::size_t joints, std::size_t n, double rate_hz) {
    MotionProfile profile;
    profile.rate_hz = rate_hz;
    profile.speed.assign(n, 0.0);
    profile.acceleration.assign(n, 0.0);
    if (n < 2 || joints == 0) return profile;
    const double h = 1.0 / rate_hz;
    auto at = [&](std::size_t f, std::size_t j) -> const glm::dvec3& { return p[f * joints + j]; };
    for (std::size_t f = 0; f < n; ++f) {
        double speed = 0.0, acceleration = 0.0;
        for (std::size_t j = 0; j < joints; ++j) {
            if (f == 0)
                speed += glm::length(at(1, j) - at(0, j)) / h;
            else if (f + 1 == n)
                speed += glm::length(at(f, j) - at(f - 1, j)) / h;
            else {
                speed += glm::length(at(f + 1, j) - at(f - 1, j)) / (2.0 * h);
                acceleration += glm::length(at(f + 1, j) - 2.0 * at(f, j) + at(f - 1, j)) / (h * h);
            }
        }
        profile.speed[f] = speed / double(joints);
        profile.acceleration[f] = acceleration / double(joints);
    }
    if (n >= 3) {
        profile.acceleration.front() = profile.acceleration[1];
        profile.acceleration.back() = profile.acceleration[n - 2];
    }
    return profile;
}

StageExtraction finish(const Clip& clip, const std::vector<glm::dvec3>& positions, StageExtraction result,
                       const StageExtractionParams& params) {
    result.stages = label(clip, positions, result.boundaries, params);
    return result;
}

} // namespace

MotionProfile motion_profile(const Clip& clip, const Skeleton& skeleton) {
    return profile_of(world_joint_positions(clip, skeleton), clip.joint_count(), clip.frame_count(), clip.rate_hz);
}

StageExtraction analyze_stages(const Clip& clip, const Skeleton& skeleton, const StageExtractionParams& params) {
    if (params.travelling_cycle) return analyze_gait_stages(clip, skeleton, params);
    const std::vector<glm::dvec3> positions = world_joint_positions(clip, skeleton);
    const std::size_t n = clip.frame_count();
    StageExtraction result;
    result.profile = profile_of(positions, clip.joint_count(), n, clip.rate_hz);
    if (n < 3) return finish(clip, positions, std::move(result), params);
    const std::vector<double>& v = result.profile.speed;
    const std::vector<double>& a = result.profile.acceleration;

    const double min_speed = *std::min_element(v.begin() + 1, v.end() - 1);
    result.speed_threshold =
        std::max({min_speed * (1.0 + params.p), params.still_fraction * percentile(v, 0.9), params.still_floor_mps});
    const std::size_t window = frames_for(params.acceleration_tolerance_s, clip.rate_hz);
    const std::size_t merge = frames_for(params.merge_s, clip.rate_hz);

    std::vector<std::size_t> candidates;
    for (std::size_t f = 1; f + 1 < n; ++f) {
        if (!local_minimum(v, f) || v[f] > result.speed_threshold) continue;
        const std::size_t g0 = f > window ? f - window : 1;
        const std::size_t g1 = std::min(f + window, n - 2);
        bool acceleration_minimum = false;
        for (std::size_t g = g0; g <= g1 && !acceleration_minimum; ++g)
            acceleration_minimum = local_minimum(a, g);
        if (acceleration_minimum) candidates.push_back(f);
    }

    // Runs of candidates within `merge` frames are one pose, at the slowest frame (middle on ties).
    for (std::size_t i = 0; i < candidates.size();) {
        std::size_t k = i + 1;
        while (k < candidates.size() && candidates[k] - candidates[k - 1] <= merge)
            ++k;
        const std::size_t first = candidates[i], last = candidates[k - 1];
        if (first > merge && last + merge < n - 1) {
            double slowest = v[first];
            for (std::size_t c = i; c < k; ++c)
                slowest = std::min(slowest, v[candidates[c]]);
            std::vector<std::size_t> ties;
            for (std::size_t c = i; c < k; ++c)
                if (v[candidates[c]] <= slowest + 1e-9 * result.speed_threshold) ties.push_back(candidates[c]);
            result.extreme_poses.push_back(ties[(ties.size() - 1) / 2]);
        }
        i = k;
    }
    result.boundaries = result.extreme_poses.size() > 4
                            ? most_significant(result.extreme_poses, 4, positions, clip.joint_count(), n)
                            : result.extreme_poses;
    return finish(clip, positions, std::move(result), params);
}

StageExtraction analyze_gait_stages(const Clip& clip, const Skeleton& skeleton, const StageExtractionParams& params) {
    const SkeletonPartition partition = partition_skeleton(skeleton);
    const std::vector<FootChain> legs = find_legs(skeleton, partition);
    const std::size_t n = clip.frame_count(), joints = clip.joint_count();
    if (legs.size() < 2 || n < 3) {
        StageExtractionParams plain = params;
        plain.travelling_cycle = false;
        return analyze_stages(clip, skeleton, plain);
    }
    const std::vector<glm::dvec3> positions = world_joint_positions(clip, skeleton);
    StageExtraction result;
    result.profile = profile_of(positions, joints, n, clip.rate_hz);

    // Per frame, the set of planted feet as bits.
    std::vector<unsigned> planted(n, 0u);
    for (std::size_t l = 0; l < legs.size() && l < 32; ++l) {
        const std::size_t ankle = legs[l].joints[2];
        std::vector<std::size_t> sole{ankle};
        for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
            if (skeleton.joints[j].parent == static_cast<int>(ankle)) {
                sole.push_back(j);
                break;
            }
        for (const std::size_t j : sole) {
            double lowest = std::numeric_limits<double>::infinity();
            for (std::size_t f = 0; f < n; ++f) lowest = std::min(lowest, positions[f * joints + j].y);
            for (std::size_t f = 0; f < n; ++f) {
                const std::size_t a = f == 0 ? 0 : f - 1, b = f + 1 < n ? f + 1 : f;
                const glm::dvec3 d = (positions[b * joints + j] - positions[a * joints + j]) *
                                     (clip.rate_hz / static_cast<double>(b - a));
                if (positions[f * joints + j].y - lowest <= params.contact_height_m &&
                    glm::length(d) < params.contact_speed_mps)
                    planted[f] |= 1u << l;
            }
        }
    }
    const double margin = params.merge_s * clip.rate_hz + 1e-9;
    for (std::size_t f = 1; f < n; ++f)
        if (planted[f] != planted[f - 1] && static_cast<double>(f) > margin &&
            static_cast<double>(n - 1 - f) > margin)
            result.extreme_poses.push_back(f);
    result.boundaries.assign(result.extreme_poses.begin(),
                             result.extreme_poses.begin() +
                                 static_cast<std::ptrdiff_t>(std::min<std::size_t>(4, result.extreme_poses.size())));
    const double duration = clip.duration();
    result.stages.ends.fill(duration);
    for (std::size_t i = 0; i < result.boundaries.size(); ++i)
        result.stages.ends[i] = std::min(static_cast<double>(result.boundaries[i]) / clip.rate_hz, duration);
    result.stages.source = StageSource::computed;
    return result;
}

Stages extract_stages(const Clip& clip, const Skeleton& skeleton, const StageExtractionParams& params) {
    StageExtraction found = analyze_stages(clip, skeleton, params);
    // A clip that never comes to rest (game clips blend through their poses: RobotExpressive's
    // Punch) has fewer than two extreme poses, and would be all execution: the Time and Weight
    // modifiers would then have no anticipation or follow-through to work on. Its keyframe
    // reduction's stages (§5.3.2's alternative) are taken instead.
    if (!params.travelling_cycle && found.extreme_poses.empty() && clip.frame_count() >= 8) {
        // Execution is the fast part: the run of frames about the fastest one moving at half its
        // speed or more; anticipation leads into it from the slowest frame before, follow-through
        // leads out of it to the slowest frame after, the rest is preparation and transition.
        const std::vector<double>& v = found.profile.speed;
        const std::size_t n = v.size();
        const std::size_t peak = std::size_t(std::max_element(v.begin() + 1, v.end() - 1) - v.begin());
        std::size_t e0 = peak, e1 = peak;
        while (e0 > 1 && v[e0 - 1] >= 0.5 * v[peak])
            --e0;
        while (e1 + 2 < n && v[e1 + 1] >= 0.5 * v[peak])
            ++e1;
        const std::size_t a0 = std::size_t(std::min_element(v.begin(), v.begin() + std::ptrdiff_t(e0) + 1) - v.begin());
        const std::size_t f1 = std::size_t(std::min_element(v.begin() + std::ptrdiff_t(e1), v.end()) - v.begin());
        // Only a clip whose fastest part stands out (twice its median speed) has that shape.
        if (v[peak] >= 2.0 * percentile(v, 0.5) && e0 > a0 && f1 > e1 && e1 > e0) {
            const double rate = clip.rate_hz, D = clip.duration();
            Stages s;
            s.source = StageSource::computed;
            s.ends = {double(a0) / rate, double(e0) / rate, double(e1) / rate, std::min(double(f1) / rate, D), D};
            return s;
        }
    }
    return found.stages;
}

Stages resolve_stages(const Clip& clip, const Skeleton& skeleton, const std::optional<Stages>& manual,
                      const StageExtractionParams& params) {
    if (!manual) return extract_stages(clip, skeleton, params);
    Stages s = *manual;
    const Location where{{}, {}, {}, clip_where(clip.name) + ", manual stages"};
    s.validate(where);
    const double duration = clip.duration();
    const double tolerance = clip.rate_hz > 0.0 ? 0.5 / clip.rate_hz : 0.0;
    if (std::abs(s.duration() - duration) > tolerance + 1e-12)
        throw Error(where, "the last stage ends at " + number_text(s.duration()) + " s but the clip lasts " +
                               number_text(duration) + " s");
    for (double& e : s.ends)
        e = std::min(e, duration);
    s.ends.back() = duration;
    s.source = StageSource::manual;
    return s;
}

StageExtraction analyze_stages_rdp(const Clip& clip, const Skeleton& skeleton, const StageExtractionParams& params) {
    const std::vector<glm::dvec3> positions = world_joint_positions(clip, skeleton);
    StageExtraction result;
    result.profile = profile_of(positions, clip.joint_count(), clip.frame_count(), clip.rate_hz);
    const std::vector<std::size_t> keys = rdp_top_keyframes(detail::pose_curve_of(positions, clip.joint_count()),
                                                            3 * clip.joint_count(), 4, params.rdp_min_error_m);
    for (std::size_t i = 1; i + 1 < keys.size(); ++i)
        result.boundaries.push_back(keys[i]);
    result.extreme_poses = result.boundaries;
    return finish(clip, positions, std::move(result), params);
}


} // namespace smd::animation
