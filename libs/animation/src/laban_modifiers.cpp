// Laban modifiers, thesis §5.4.3: Time (stage-wise down-scale and retiming) and Weight (motion
// scale, arc-length retiming, reshaping), and their combination (Time first).
//
// Decisions where the text is silent or garbled: docs/decisions.md#543-laban-modifiers. In detail:
//  - Time's one eq. 5.1 over preparation and anticipation scales about the clip's first frame and is
//    followed by eq. 5.2 cohesion. Its retiming f maps source time to output time (a near 0 "masks" a
//    stage, as §5.4.2 says), so the output pose at τ is the source pose at f⁻¹(τ); stages the
//    formulas do not name keep their timing.
//  - Weight's V̄_e (eq. 5.4) is the mean world joint speed at each frame (Light's floor: light_speed_floor);
//    eq. 5.5 then maps output time t to source time γ(t) T / L.
//  - A weight of exactly zero leaves its modifier out entirely, so neutral is bit-for-bit the input.
//
// Speed (a 2 s, 43-joint clip in well under a millisecond): the stages are fused without changing
// a bit of the result of motion_scale → retime → motion_scale → preserve_contacts → retime →
// reshape. Time's scale is computed lazily, for the source frames the retiming reads; a clip the
// modifiers own is retimed in place, a source frame that a later output frame still reads being
// kept in a small ring before it is overwritten; the feet before Weight's scale are found once (FK
// along the legs only) for both the contacts and their target heights. So no intermediate clip is
// allocated: stylize() allocates its output and a few small buffers, which a StylizeWorkspace
// keeps from one call to the next (with the frames of a recycled output).

#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/attachments.hpp>

#include "operators_internal.hpp"

#include <smd/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace smd::animation {

struct StylizeWorkspace::Buffers {
    // Time's scale: the start and old end poses, the scaled end, the cohesion of each joint.
    std::vector<Transform> start, old_end, now_end;
    std::vector<detail::ScaledRotation> cohesion;
    std::vector<glm::dvec3> shift;
    // Retiming: the bracket of every output frame, the first source frame still needed from each
    // output frame on, the ring of overwritten source frames, two loaded frames, one output frame.
    std::vector<detail::SampleAt> at;
    std::vector<std::size_t> needed_from;
    std::vector<Transform> ring, loaded, pose;
    // Weight: legs, feet before the scale, contacts, speeds, the arc length.
    std::vector<FootChain> legs;
    std::vector<glm::dvec3> feet;
    std::vector<char> contacts;
    detail::FootScratch foot;
    std::vector<Transform> scale_start, scale_end;
    std::vector<double> speed, gamma;
    detail::SpeedScratch speeds;
    // Frames of a recycled output.
    std::vector<Transform> spare;
};

StylizeWorkspace::StylizeWorkspace() : buffers_(std::make_unique<Buffers>()) {}
StylizeWorkspace::~StylizeWorkspace() = default;
StylizeWorkspace::StylizeWorkspace(StylizeWorkspace&&) noexcept = default;
StylizeWorkspace& StylizeWorkspace::operator=(StylizeWorkspace&&) noexcept = default;

void StylizeWorkspace::recycle(Clip&& finished) {
    std::vector<Transform> frames = finished.release_frames();
    if (frames.capacity() > buffers_->spare.capacity()) buffers_->spare = std::move(frames);
    finished = Clip{};
}

namespace {

using Buffers = StylizeWorkspace::Buffers;

void check_effort(double value, const char* what, const Clip& clip) {
    if (!std::isfinite(value) || value < -1.0 || value > 1.0)
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"},
                    std::string(what) + " must be in [-1, 1], got " + std::to_string(value));
}

// The last stage ends with the output clip, (n − 1) / rate: the stages before it end no later (a
// retimed end can exceed that duration by an ulp when the transition is empty).
void end_at_duration(StylizedClip& out) {
    const double duration = out.clip.duration();
    for (double& end : out.stages.ends)
        end = std::min(end, duration);
    out.stages.ends[stage_index(ActionStage::transition)] = duration;
}

void check_stages(const Stages& stages, const Clip& clip) {
    const Location at{{}, {}, {}, "animation '" + clip.name + "', stages"};
    stages.validate(at);
    if (std::abs(stages.duration() - clip.duration()) > 1.5 / clip.rate_hz)
        throw Error(at, "the last stage ends at " + std::to_string(stages.duration()) + " s but the clip lasts " +
                            std::to_string(clip.duration()) + " s");
}

std::size_t frame_at(const Clip& clip, double t) {
    const double f = std::round(t * clip.rate_hz);
    return static_cast<std::size_t>(std::clamp(f, 0.0, double(clip.frame_count() - 1)));
}

// The frame count and rate of the clip retime() makes.
struct Shape {
    std::size_t frame_count = 0;
    double rate_hz = 30.0;
};

Shape retimed_shape(const Clip& clip, double output_duration, double rate_hz) {
    if (!(rate_hz > 0.0) || !(output_duration >= 0.0) || !std::isfinite(output_duration))
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"}, "retiming needs a rate and a duration");
    const Clip out = uniform_clip({}, 0, output_duration, rate_hz);
    return {out.frame_count(), out.rate_hz};
}

// A source clip as sample() sees it.
struct Source {
    std::size_t frame_count = 0;
    std::size_t joint_count = 0;
    double rate_hz = 30.0;
    double duration = 0.0;
    explicit Source(const Clip& clip)
        : frame_count(clip.frame_count()), joint_count(clip.joint_count()), rate_hz(clip.rate_hz),
          duration(clip.duration()) {}
};

// retime()'s loop: output frame g (of `shape`, into `out`, at least its frames × the source's
// joints) shows the source pose at source_time(τ_g) clamped to the source's duration, sampled as
// sample() does from the frames load(k, raw k, buffer) returns (raw k itself, or Time's scale of
// it). With `source` null the source's raw frames are `out` itself (at least as many as the source
// has): output frame g overwrites source frame g, which is first kept in the ring when a later
// output still reads it.
template <class SourceTime, class Load>
void retime_frames(Buffers& b, const Source& src, const Transform* source, const Shape& shape,
                   std::vector<Transform>& out, double output_duration, const SourceTime& source_time,
                   const Load& load) {
    const std::size_t n = src.frame_count, m = shape.frame_count, joints = src.joint_count;
    if (n == 0) { // sample() leaves the new frames as they are
        std::fill(out.begin(), out.end(), Transform{});
        return;
    }
    b.at.resize(m);
    for (std::size_t g = 0; g < m; ++g) {
        const double tau = g + 1 == m ? output_duration : double(g) / shape.rate_hz;
        b.at[g] = detail::sample_at(n, src.rate_hz, std::clamp(source_time(tau), 0.0, src.duration));
    }
    const bool in_place = source == nullptr;
    std::size_t ring_frames = 0;
    if (in_place) {
        b.needed_from.resize(m + 1);
        b.needed_from[m] = std::numeric_limits<std::size_t>::max();
        for (std::size_t g = m; g-- > 0;)
            b.needed_from[g] = std::min(b.needed_from[g + 1], b.at[g].f);
        for (std::size_t g = 0; g < std::min(n, m); ++g)
            if (g >= b.needed_from[g + 1]) ring_frames = std::max(ring_frames, g - b.needed_from[g + 1] + 1);
        b.ring.resize(ring_frames * joints);
    }
    b.pose.resize(joints);
    b.loaded.resize(2 * joints);
    std::size_t loaded_index[2] = {std::numeric_limits<std::size_t>::max(), std::numeric_limits<std::size_t>::max()};
    std::size_t written = 0; // output frames already in out
    const auto raw = [&](std::size_t k) -> const Transform* {
        if (!in_place) return source + k * joints;
        if (k < written) return b.ring.data() + (k % ring_frames) * joints;
        return out.data() + k * joints;
    };
    // Load source frame k, keeping `keep` (the other frame of the bracket) loaded.
    const auto frame = [&](std::size_t k, std::size_t keep) -> std::span<const Transform> {
        const Transform* r = raw(k);
        if constexpr (std::is_same_v<Load, std::nullptr_t>) {
            (void)keep;
            return {r, joints};
        } else {
            for (std::size_t s = 0; s < 2; ++s)
                if (loaded_index[s] == k) return {b.loaded.data() + s * joints, joints};
            const std::size_t s = loaded_index[0] == keep ? 1 : 0;
            loaded_index[s] = k;
            const std::span<Transform> into(b.loaded.data() + s * joints, joints);
            load(k, std::span<const Transform>(r, joints), into);
            return into;
        }
    };
    for (std::size_t g = 0; g < m; ++g) {
        const detail::SampleAt& at = b.at[g];
        const std::span<const Transform> a = frame(at.f, at.copy ? at.f : at.f + 1);
        const std::span<const Transform> c = at.copy ? a : frame(at.f + 1, at.f);
        if (!in_place) {
            detail::sample_frames(a, c, at, std::span<Transform>(out.data() + g * joints, joints));
            continue;
        }
        detail::sample_frames(a, c, at, b.pose);
        if (g < n && g + 1 < m && g >= b.needed_from[g + 1])
            std::copy_n(out.data() + g * joints, joints, b.ring.data() + (g % ring_frames) * joints);
        std::copy(b.pose.begin(), b.pose.end(), out.data() + g * joints);
        written = g + 1;
    }
}

// Storage for an output's frames: the workspace's recycled storage when it has some.
std::vector<Transform> output_frames(Buffers& b) {
    std::vector<Transform> frames = std::move(b.spare);
    b.spare = {};
    return frames;
}

// apply_time after its checks, time ≠ 0. `owned` non-null: the clip is `*owned`, retimed in place
// (`original` is it); else the output goes into the workspace's recycled storage and `original`
// is left as it is.
StylizedClip time_modifier(const Clip& original, Clip* owned, const SkeletonPartition& partition, const Stages& stages,
                           double time, const StylizeParams& params, Buffers& b) {
    const Source src(original);
    const std::size_t joints = src.joint_count;
    const double c = 1.0 / (3.0 * std::abs(time) + 1.0);
    const std::size_t last = frame_at(original, stages.end(ActionStage::anticipation));
    const bool scaled = last > 0;
    if (scaled && last >= src.frame_count) // an empty clip, as motion_scale reports it
        throw Error(Location{{}, {}, {}, "animation '" + original.name + "'"},
                    "motion scale: frames 0–" + std::to_string(last) + " are not inside the clip's " +
                        std::to_string(src.frame_count) + " frames");
    if (scaled && partition.classes.size() != joints)
        throw Error(Location{{}, {}, {}, "animation '" + original.name + "'"}, "the partition is of another skeleton");

    StageRetiming retiming;
    retiming.source = stages;
    retiming.timing_of(ActionStage::anticipation).a = time >= 0.0 ? 1.0 / (1.0 - 0.5 * time) : 1.0 + 0.5 * time;
    retiming.timing_of(ActionStage::execution).a = time >= 0.0 ? 1.0 / (1.0 + 2.0 * time) : 1.0 - 2.0 * time;
    retiming.timing_of(ActionStage::execution).b = 1.0 - 0.4 * time;
    const double output_duration = retiming.forward(retiming.source.duration());
    const Shape shape = retimed_shape(original, output_duration, params.rate_hz);

    // Eq. 5.1 over preparation and anticipation (frames 0 … last, about frame 0, full), eq. 5.2 after
    // them: motion_scale's arithmetic, applied to each source frame as the retiming reads it.
    const bool cohesion = scaled && last + 1 < src.frame_count;
    const double t_e = double(last) / src.rate_hz, t_n = double(src.frame_count - 1) / src.rate_hz;
    const auto scale = [&](std::size_t k, std::span<const Transform> raw, std::span<Transform> into) {
        if (k <= last) {
            for (std::size_t j = 0; j < joints; ++j) {
                const Transform& start = b.start[j];
                const glm::dquat d = start.rotation * glm::inverse(raw[j].rotation);
                into[j].rotation = glm::normalize(glm::inverse(scale_rotation(d, c)) * start.rotation);
                into[j].translation = start.translation + c * (raw[j].translation - start.translation);
                into[j].scale = raw[j].scale;
            }
            return;
        }
        const double w = 1.0 - (double(k) / src.rate_hz - t_e) / (t_n - t_e);
        for (std::size_t j = 0; j < joints; ++j) {
            into[j].rotation = glm::normalize(b.cohesion[j].at(w) * raw[j].rotation);
            into[j].translation = raw[j].translation + b.shift[j] * w;
            into[j].scale = raw[j].scale;
        }
    };
    if (scaled) {
        b.start.assign(original.frame(0).begin(), original.frame(0).end());
        b.old_end.assign(original.frame(last).begin(), original.frame(last).end());
        if (cohesion) {
            b.now_end.resize(joints);
            scale(last, original.frame(last), b.now_end);
            b.cohesion.clear();
            b.shift.clear();
            for (std::size_t j = 0; j < joints; ++j) {
                b.cohesion.emplace_back(b.now_end[j].rotation * glm::inverse(b.old_end[j].rotation));
                b.shift.push_back(b.now_end[j].translation - b.old_end[j].translation);
            }
        }
    }

    const auto source_time = [&](double tau) { return retiming.inverse(tau); };
    const Transform* source = owned == nullptr ? original.frames().data() : nullptr;
    std::string name = original.name;
    std::vector<RawWeightsTrack> weights;
    if (owned == nullptr)
        weights = original.weights;
    else
        weights = std::move(owned->weights);
    std::vector<Transform> frames = owned == nullptr ? output_frames(b) : owned->release_frames();
    frames.resize((owned == nullptr ? shape.frame_count : std::max(src.frame_count, shape.frame_count)) * joints);
    if (scaled)
        retime_frames(b, src, source, shape, frames, output_duration, source_time, scale);
    else
        retime_frames(b, src, source, shape, frames, output_duration, source_time, nullptr);
    Clip retimed(std::move(name), joints, shape.frame_count, shape.rate_hz, std::move(frames));
    retimed.weights = std::move(weights);
    StylizedClip out{std::move(retimed), retiming.output_ends()};
    end_at_duration(out);
    return out;
}

// apply_weight after its checks, weight ≠ 0, on a clip it owns (scaled and retimed in place).
StylizedClip weight_modifier(Clip&& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                             const Stages& stages, double weight, const StylizeParams& params, Buffers& b) {
    // 1. Motion scale of the whole clip, feet kept on the ground: their positions before the scale
    // give both the contacts and the heights to restore.
    b.legs.clear();
    if (params.preserve_contacts) b.legs = find_legs(skeleton, partition);
    const bool paths = detail::legs_are_paths(skeleton, b.legs);
    Clip before; // only for legs that are not ancestor paths (never from find_legs)
    if (!b.legs.empty()) {
        if (paths) {
            detail::foot_positions(clip, skeleton, b.legs, b.feet, b.foot);
            detail::contacts_from_feet(b.feet, clip.frame_count(), b.legs.size(), clip.rate_hz, params.contacts,
                                       b.contacts);
        } else {
            before = clip;
        }
    }
    const double c = weight < 0.0 ? 1.0 / (1.0 - weight) : 1.0 + weight;
    if (clip.frame_count() > 1)
        detail::motion_scale(clip, partition, 0, clip.frame_count() - 1, c, params.weight_scale, b.scale_start,
                             b.scale_end);
    if (!b.legs.empty()) {
        if (paths)
            detail::preserve_contacts(clip, b.feet, skeleton, b.legs, b.contacts, b.foot);
        else
            preserve_contacts(clip, before, skeleton, b.legs, detect_contacts(before, skeleton, b.legs, params.contacts));
    }
    // 2. Arc-length retiming with speeds raised to α L_w (eq. 5.4–5.5), duration kept.
    detail::mean_joint_speeds(clip, skeleton, b.speed, b.speeds, partition.pelvis);
    const std::vector<double>& speed = b.speed;
    const double top = speed.empty() ? 0.0 : *std::max_element(speed.begin(), speed.end());
    std::vector<double>& gamma = b.gamma;
    gamma.assign(clip.frame_count(), 0.0);
    if (top > 0.0) {
        const double exponent = params.weight_alpha * weight;
        for (std::size_t i = 1; i < clip.frame_count(); ++i) {
            double v = speed[i - 1] / top;
            if (exponent < 0.0) v = std::max(v, params.light_speed_floor);
            gamma[i] = gamma[i - 1] + std::pow(v, exponent) / clip.rate_hz;
        }
    }
    const Source src(clip);
    const double length = gamma.empty() ? 0.0 : gamma.back(), duration = src.duration;
    const auto source_time = [&](double t) {
        if (length <= 0.0 || src.frame_count < 2) return t;
        const double x = std::clamp(t * src.rate_hz, 0.0, double(src.frame_count - 1));
        const auto i = std::min(static_cast<std::size_t>(x), src.frame_count - 2);
        const double w = x - double(i);
        return ((1.0 - w) * gamma[i] + w * gamma[i + 1]) * duration / length;
    };
    const Shape shape = retimed_shape(clip, duration, params.rate_hz);
    std::vector<Transform> frames = clip.release_frames();
    frames.resize(std::max(src.frame_count, shape.frame_count) * src.joint_count);
    retime_frames(b, src, nullptr, shape, frames, duration, source_time, nullptr);
    Clip retimed(clip.name, src.joint_count, shape.frame_count, shape.rate_hz, std::move(frames));
    retimed.weights = std::move(clip.weights);
    StylizedClip out{std::move(retimed), stages};
    // Stage ends move with the retiming: the output time at which each source end is shown.
    for (std::size_t k = 0; k < 5; ++k) {
        double lo = 0.0, hi = duration;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (source_time(mid) < stages.ends[k] ? lo : hi) = mid;
        }
        out.stages.ends[k] = hi;
    }
    end_at_duration(out);
    // 3. Reshape: rising posture for Light, sinking for Strong.
    reshape(out.clip, partition, out.stages, ReshapeFeature::horizontal, params.reshape_factor * weight);
    return out;
}

StylizedClip apply_time_with(Clip clip, const SkeletonPartition& partition, const Stages& stages, double time,
                             const StylizeParams& params, Buffers& b) {
    check_effort(time, "Time", clip);
    check_stages(stages, clip);
    if (time == 0.0) return {std::move(clip), stages};
    return time_modifier(clip, &clip, partition, stages, time, params, b);
}

StylizedClip apply_weight_with(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                               const Stages& stages, double weight, const StylizeParams& params, Buffers& b) {
    check_effort(weight, "Weight", clip);
    check_stages(stages, clip);
    if (weight == 0.0) return {std::move(clip), stages};
    StylizedClip out = weight_modifier(std::move(clip), skeleton, partition, stages, weight, params, b);
    keep_attached(skeleton, partition.attachments, out.clip); // the helpers follow the reshaped body
    return out;
}

StylizedClip stylize_with(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                          const Stages& stages, std::optional<double> time, std::optional<double> weight,
                          const StylizeParams& params, Buffers& b) {
    const bool timed = time && *time != 0.0, weighted = weight && *weight != 0.0;
    if (!timed) {
        if (!weighted) return StylizedClip{clip, stages};
        Clip copy(clip.name, clip.joint_count(), clip.frame_count(), clip.rate_hz, output_frames(b));
        std::copy(clip.frames().begin(), clip.frames().end(), copy.frames().begin());
        copy.weights = clip.weights;
        return apply_weight_with(std::move(copy), skeleton, partition, stages, *weight, params, b);
    }
    // Time straight from the caller's clip into the output's frames (no copy of the input).
    check_effort(*time, "Time", clip);
    check_stages(stages, clip);
    StylizedClip out = time_modifier(clip, nullptr, partition, stages, *time, params, b);
    if (weighted)
        out = apply_weight_with(std::move(out.clip), skeleton, partition, out.stages, *weight, params, b);
    else
        keep_attached(skeleton, partition.attachments, out.clip);
    return out;
}

} // namespace

StylizedClip apply_time(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                        const Stages& stages, double time, const StylizeParams& params) {
    Buffers b;
    StylizedClip out = apply_time_with(std::move(clip), partition, stages, time, params, b);
    keep_attached(skeleton, partition.attachments, out.clip);
    return out;
}

StylizedClip apply_time(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                        const Stages& stages, double time, const StylizeParams& params,
                        StylizeWorkspace& workspace) {
    StylizedClip out = apply_time_with(std::move(clip), partition, stages, time, params, workspace.buffers());
    keep_attached(skeleton, partition.attachments, out.clip);
    return out;
}

StylizedClip apply_weight(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                          const Stages& stages, double weight, const StylizeParams& params) {
    Buffers b;
    return apply_weight_with(std::move(clip), skeleton, partition, stages, weight, params, b);
}

StylizedClip apply_weight(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                          const Stages& stages, double weight, const StylizeParams& params,
                          StylizeWorkspace& workspace) {
    return apply_weight_with(std::move(clip), skeleton, partition, stages, weight, params, workspace.buffers());
}

StylizedClip stylize(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                     const Stages& stages, std::optional<double> time, std::optional<double> weight,
                     const StylizeParams& params) {
    Buffers b;
    return stylize_with(clip, skeleton, partition, stages, time, weight, params, b);
}

StylizedClip stylize(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                     const Stages& stages, std::optional<double> time, std::optional<double> weight,
                     const StylizeParams& params, StylizeWorkspace& workspace) {
    return stylize_with(clip, skeleton, partition, stages, time, weight, params, workspace.buffers());
}

} // namespace smd::animation
