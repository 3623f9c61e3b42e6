// Laban modifiers, thesis §5.4.3: Time (stage-wise down-scale and retiming) and Weight (motion
// scale, arc-length retiming, reshaping), and their combination (Time first).
//
// Decisions where the text is silent or garbled:
//  - The Time down-scale of "preparation and anticipation" is one eq. 5.1 application over both
//    stages, about the clip's first frame, followed by eq. 5.2 cohesion; scaling each stage about
//    its own start would tear the pose at their boundary.
//  - The retiming formulas are used as printed, t in seconds from the stage's start; f maps source
//    time to output time (a near 0 "masks" a stage, as §5.4.2 says), so the output pose at τ is the
//    source pose at f⁻¹(τ). Stages the formulas do not name keep their timing.
//  - Eq. 5.4's V̄_e is the mean world joint speed at each frame, normalized by its maximum over the
//    clip so that V̄^(αL_w) does not depend on units or frame rate ("values between 0 and 1"); for
//    Light (negative exponent) it is floored at light_speed_floor so the weights stay finite. Eq. 5.5
//    then maps output time t to source time γ(t) T / L: the duration is unchanged.
//  - A weight of exactly zero leaves its modifier out entirely, so neutral is bit-for-bit the input.

#include <smd/animation/laban_modifiers.hpp>

#include <smd/error.hpp>

#include <algorithm>
#include <cmath>

namespace smd::animation {

namespace {

void check_effort(double value, const char* what, const Clip& clip) {
    if (!std::isfinite(value) || value < -1.0 || value > 1.0)
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"},
                    std::string(what) + " must be in [-1, 1], got " + std::to_string(value));
}

void check_stages(const StageEnds& stages, const Clip& clip) {
    double previous = 0.0;
    for (const double e : stages) {
        if (!(e >= previous - 1e-9))
            throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"}, "stage ends must not decrease");
        previous = e;
    }
    if (std::abs(stages[kTransition] - clip.duration()) > 1.5 / clip.rate_hz)
        throw Error(Location{{}, {}, {}, "animation '" + clip.name + "'"},
                    "the last stage ends at " + std::to_string(stages[kTransition]) + " s but the clip lasts " +
                        std::to_string(clip.duration()) + " s");
}

std::size_t frame_at(const Clip& clip, double t) {
    const double f = std::round(t * clip.rate_hz);
    return static_cast<std::size_t>(std::clamp(f, 0.0, double(clip.frame_count - 1)));
}

} // namespace

StylizedClip apply_time(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                        const StageEnds& stages, double time, const StylizeParams& params) {
    check_effort(time, "Time", clip);
    check_stages(stages, clip);
    (void)skeleton;
    if (time == 0.0) return {std::move(clip), stages};
    Clip& scaled = clip;
    const double c = 1.0 / (3.0 * std::abs(time) + 1.0);
    const std::size_t end_anticipation = frame_at(scaled, stages[kAnticipation]);
    if (end_anticipation > 0) motion_scale(scaled, partition, 0, end_anticipation, c, ScaleMode::full);

    StageRetiming retiming;
    retiming.source = stages;
    retiming.timing[kAnticipation].a = time >= 0.0 ? 1.0 / (1.0 - 0.5 * time) : 1.0 + 0.5 * time;
    retiming.timing[kExecution].a = time >= 0.0 ? 1.0 / (1.0 + 2.0 * time) : 1.0 - 2.0 * time;
    retiming.timing[kExecution].b = 1.0 - 0.4 * time;
    StylizedClip out{retime(scaled, retiming, params.rate_hz), retiming.output_ends()};
    out.stages[kTransition] = out.clip.duration();
    return out;
}

StylizedClip apply_weight(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                          const StageEnds& stages, double weight, const StylizeParams& params) {
    check_effort(weight, "Weight", clip);
    check_stages(stages, clip);
    if (weight == 0.0) return {std::move(clip), stages};
    // 1. Motion scale of the whole clip, feet kept on the ground (the clip before scaling is kept
    // only when there are feet to put back).
    const std::vector<FootChain> legs =
        params.preserve_contacts ? find_legs(skeleton, partition) : std::vector<FootChain>{};
    const Clip before = legs.empty() ? Clip{} : clip;
    Clip& scaled = clip;
    const double c = weight < 0.0 ? 1.0 / (1.0 - weight) : 1.0 + weight;
    if (scaled.frame_count > 1) motion_scale(scaled, partition, 0, scaled.frame_count - 1, c, params.weight_scale);
    if (!legs.empty())
        preserve_contacts(scaled, before, skeleton, legs, detect_contacts(before, skeleton, legs, params.contacts));
    // 2. Arc-length retiming with speeds raised to α L_w (eq. 5.4–5.5), duration kept.
    std::vector<double> speed = mean_joint_speeds(scaled, skeleton);
    const double top = speed.empty() ? 0.0 : *std::max_element(speed.begin(), speed.end());
    std::vector<double> gamma(scaled.frame_count, 0.0);
    if (top > 0.0) {
        const double exponent = params.weight_alpha * weight;
        for (std::size_t i = 1; i < scaled.frame_count; ++i) {
            double v = speed[i - 1] / top;
            if (exponent < 0.0) v = std::max(v, params.light_speed_floor);
            gamma[i] = gamma[i - 1] + std::pow(v, exponent) / scaled.rate_hz;
        }
    }
    const double length = gamma.back(), duration = scaled.duration();
    const auto source_time = [&](double t) {
        if (length <= 0.0 || scaled.frame_count < 2) return t;
        const double x = std::clamp(t * scaled.rate_hz, 0.0, double(scaled.frame_count - 1));
        const auto i = std::min(static_cast<std::size_t>(x), scaled.frame_count - 2);
        const double w = x - double(i);
        return ((1.0 - w) * gamma[i] + w * gamma[i + 1]) * duration / length;
    };
    StylizedClip out{retime(scaled, source_time, duration, params.rate_hz), {}};
    // Stage ends move with the retiming: the output time at which each source end is shown.
    for (std::size_t k = 0; k < 5; ++k) {
        double lo = 0.0, hi = duration;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (source_time(mid) < stages[k] ? lo : hi) = mid;
        }
        out.stages[k] = k == kTransition ? out.clip.duration() : hi;
    }
    // 3. Reshape: rising posture for Light, sinking for Strong.
    reshape(out.clip, partition, out.stages, ReshapeFeature::horizontal, params.reshape_factor * weight);
    return out;
}

StylizedClip stylize(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                     const StageEnds& stages, std::optional<double> time, std::optional<double> weight,
                     const StylizeParams& params) {
    const bool timed = time && *time != 0.0, weighted = weight && *weight != 0.0;
    if (!timed)
        return weighted ? apply_weight(clip, skeleton, partition, stages, *weight, params) : StylizedClip{clip, stages};
    StylizedClip out = apply_time(clip, skeleton, partition, stages, *time, params);
    if (weighted) out = apply_weight(std::move(out.clip), skeleton, partition, out.stages, *weight, params);
    return out;
}

} // namespace smd::animation
