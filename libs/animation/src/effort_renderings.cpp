// Effort-labelled gestures from real motion (effort_renderings.hpp).
#include <smd/animation/effort_renderings.hpp>

#include <smd/animation/attachments.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace smd::animation {

const char* to_string(EffortRendering rendering) noexcept {
    switch (rendering) {
    case EffortRendering::modifiers: return "modifiers";
    case EffortRendering::kinematic: return "kinematic";
    }
    return "?";
}

EffortRendering parse_effort_rendering(std::string_view text) {
    if (text == "modifiers") return EffortRendering::modifiers;
    if (text == "kinematic") return EffortRendering::kinematic;
    throw Error("unknown Effort rendering '" + std::string(text) + "' (the renderings are 'modifiers' and 'kinematic')");
}

std::vector<std::pair<std::size_t, std::size_t>> gesture_windows(const Clip& clip, const Skeleton& skeleton,
                                                                 const glm::dmat4& placement, std::size_t joint,
                                                                 const GestureWindowParams& params) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    const auto length = static_cast<std::size_t>(std::max(2L, std::lround(params.seconds * clip.rate_hz)));
    if (joint >= skeleton.size() || clip.frame_count() < length) return out;
    std::vector<glm::dvec3> path(clip.frame_count());
    std::vector<glm::dmat4> world(skeleton.size());
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(skeleton, clip.frame(f), world, placement);
        path[f] = glm::dvec3(world[joint][3]);
    }
    const double wanted = params.min_path_fraction * rest_height(skeleton, placement);
    for (std::size_t first = 0; first + length <= clip.frame_count(); first += length) {
        double travelled = 0.0;
        for (std::size_t f = first; f + 1 < first + length; ++f)
            travelled += glm::length(path[f + 1] - path[f]);
        if (travelled >= wanted) out.emplace_back(first, first + length - 1);
    }
    return out;
}

Clip clip_window(const Clip& clip, std::size_t first, std::size_t last) {
    if (first > last || last >= clip.frame_count())
        throw Error("animation '" + clip.name + "': frames " + std::to_string(first) + "–" + std::to_string(last) +
                    " are not within its " + std::to_string(clip.frame_count()));
    Clip out(clip.name, clip.joint_count(), last - first + 1, clip.rate_hz);
    for (std::size_t f = first; f <= last; ++f)
        std::copy(clip.frame(f).begin(), clip.frame(f).end(), out.frame(f - first).begin());
    return out;
}

namespace {

// Every joint turned `gain` times as far from the window's mean pose (rotations by the mean's
// shortest-arc slerp, extrapolated beyond 1; translations linearly).
void scale_about_mean(Clip& clip, double gain) {
    const std::size_t n = clip.frame_count(), J = clip.joint_count();
    for (std::size_t j = 0; j < J; ++j) {
        glm::dquat sum(0.0, 0.0, 0.0, 0.0);
        glm::dvec3 mean_t(0.0);
        const glm::dquat first = clip.at(0, j).rotation;
        for (std::size_t f = 0; f < n; ++f) {
            glm::dquat q = clip.at(f, j).rotation;
            if (glm::dot(q, first) < 0.0) q = -q;
            sum += q;
            mean_t += clip.at(f, j).translation;
        }
        const glm::dquat mean = glm::length(sum) > 1e-12 ? glm::normalize(sum) : first;
        mean_t /= double(n);
        for (std::size_t f = 0; f < n; ++f) {
            Transform& t = clip.at(f, j);
            t.rotation = glm::normalize(mean * scale_rotation(glm::inverse(mean) * t.rotation, gain));
            t.translation = mean_t + (t.translation - mean_t) * gain;
        }
    }
}

// Gaussian smoothing of every joint's local rotation (sign-aligned components) and translation.
void smooth(Clip& clip, double sigma_seconds) {
    const std::size_t n = clip.frame_count(), J = clip.joint_count();
    const double sigma = sigma_seconds * clip.rate_hz;
    const auto radius = static_cast<std::ptrdiff_t>(std::ceil(3.0 * sigma));
    if (radius < 1 || n < 3) return;
    std::vector<double> kernel(std::size_t(2 * radius + 1));
    for (std::ptrdiff_t k = -radius; k <= radius; ++k)
        kernel[std::size_t(k + radius)] = std::exp(-0.5 * double(k * k) / (sigma * sigma));
    std::vector<Transform> column(n);
    for (std::size_t j = 0; j < J; ++j) {
        for (std::size_t f = 0; f < n; ++f) {
            column[f] = clip.at(f, j);
            if (f > 0 && glm::dot(column[f].rotation, column[f - 1].rotation) < 0.0)
                column[f].rotation = -column[f].rotation;
        }
        for (std::size_t f = 0; f < n; ++f) {
            glm::dquat q(0.0, 0.0, 0.0, 0.0);
            glm::dvec3 t(0.0);
            double total = 0.0;
            for (std::ptrdiff_t k = -radius; k <= radius; ++k) {
                const auto g = std::clamp<std::ptrdiff_t>(std::ptrdiff_t(f) + k, 0, std::ptrdiff_t(n) - 1);
                const double w = kernel[std::size_t(k + radius)];
                q += column[std::size_t(g)].rotation * w;
                t += column[std::size_t(g)].translation * w;
                total += w;
            }
            clip.at(f, j).rotation = glm::normalize(q);
            clip.at(f, j).translation = t / total;
        }
    }
}

// The kinematic rendering: amplitude and smoothing for Weight, then one time warp for both.
Clip kinematic(const Clip& window, const Skeleton& skeleton, double time, double weight, double rate_hz) {
    Clip clip = window;
    if (weight > 0.0) scale_about_mean(clip, 1.0 + 0.35 * weight);
    if (weight < 0.0) {
        scale_about_mean(clip, 1.0 + 0.3 * weight);
        smooth(clip, 0.08 * -weight);
    }
    // Output time per source frame ∝ speed^e: Strong e = −0.5 (fast parts faster, slow ones
    // slower), Light +0.5 and Sustained +1 (even pace along the arc), their exponents added.
    const std::size_t n = clip.frame_count();
    const MotionProfile motion = motion_profile(clip, skeleton);
    const double top = *std::max_element(motion.speed.begin(), motion.speed.end());
    const double e = -0.5 * weight + (time < 0.0 ? -time : 0.0);
    std::vector<double> at(n, 0.0); // output time (unnormalized) of each source frame
    for (std::size_t f = 1; f < n; ++f) {
        const double v = std::max(0.5 * (motion.speed[f - 1] + motion.speed[f]), 0.1 * top + 1e-12);
        at[f] = at[f - 1] + (top > 1e-12 ? std::pow(v / top, e) : 1.0);
    }
    const double duration = window.duration() * std::pow(2.0, -0.8 * time);
    Clip out = uniform_clip(window.name, clip.joint_count(), duration, rate_hz);
    const double span = std::max(at.back(), 1e-300);
    for (std::size_t k = 0; k < out.frame_count(); ++k) {
        double u = out.frame_count() > 1 ? double(k) / double(out.frame_count() - 1) : 0.0;
        // Sudden: the motion bunched into a burst about the middle.
        if (time > 0.0) {
            const double p = 1.0 + 2.0 * time;
            u = std::pow(u, p) / (std::pow(u, p) + std::pow(1.0 - u, p));
        }
        const double wanted = u * span;
        const auto it = std::lower_bound(at.begin(), at.end(), wanted);
        double source;
        if (it == at.begin()) {
            source = 0.0;
        } else if (it == at.end()) {
            source = window.duration();
        } else {
            const auto f = std::size_t(it - at.begin());
            const double a = at[f - 1], b = at[f];
            source = (double(f - 1) + (b > a ? (wanted - a) / (b - a) : 0.0)) / clip.rate_hz;
        }
        sample(clip, std::min(source, clip.duration()), out.frame(k));
    }
    return out;
}

} // namespace

Clip render_effort(const Clip& window, const Skeleton& skeleton, const SkeletonPartition& partition, double time,
                   double weight, EffortRendering rendering, double rate_hz) {
    if (window.frame_count() < 3) throw Error("animation '" + window.name + "': a gesture needs at least 3 frames");
    if (rendering == EffortRendering::kinematic) return kinematic(window, skeleton, time, weight, rate_hz);
    const Stages stages = resolve_stages(window, skeleton, std::nullopt);
    StylizeParams params;
    params.rate_hz = rate_hz;
    return stylize(window, skeleton, partition, stages, time != 0.0 ? std::optional<double>(time) : std::nullopt,
                   weight != 0.0 ? std::optional<double>(weight) : std::nullopt, params)
        .clip;
}

} // namespace smd::animation
