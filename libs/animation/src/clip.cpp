// Keyframe evaluation with glTF 2.0 semantics (§3.11 "Animations", Appendix C "Interpolation"):
// STEP holds the previous key, LINEAR lerps (slerp for rotations), CUBICSPLINE is the Hermite
// spline with in/out tangents scaled by the key interval; then uniform resampling into a Clip.

#include <smd/animation/clip.hpp>
#include <smd/error.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace smd::animation {

namespace {

// Index k with times[k] <= t < times[k+1] and the fraction in [0, 1]; clamped at both ends.
struct Bracket {
    std::size_t k = 0;
    double u = 0.0;
    double dt = 0.0;
    bool clamped = false;
};

Bracket bracket(const std::vector<double>& times, double t) {
    Bracket b;
    if (times.size() < 2 || t <= times.front()) {
        b.clamped = true;
        return b;
    }
    if (t >= times.back()) {
        b.k = times.size() - 1;
        b.clamped = true;
        return b;
    }
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    b.k = static_cast<std::size_t>(it - times.begin()) - 1;
    b.dt = times[b.k + 1] - times[b.k];
    b.u = b.dt > 0.0 ? (t - times[b.k]) / b.dt : 0.0;
    return b;
}

template <class T>
T hermite(const T& v0, const T& out0, const T& in1, const T& v1, double u, double dt) {
    const double u2 = u * u, u3 = u2 * u;
    return v0 * (2 * u3 - 3 * u2 + 1) + out0 * (dt * (u3 - 2 * u2 + u)) + v1 * (-2 * u3 + 3 * u2) +
           in1 * (dt * (u3 - u2));
}

template <class T, class Lerp>
T evaluate_channel(const KeyChannel<T>& c, double t, Lerp lerp) {
    const Bracket b = bracket(c.times, t);
    const bool cubic = c.interpolation == Interpolation::cubic_spline;
    auto value = [&](std::size_t k) -> const T& { return cubic ? c.values[3 * k + 1] : c.values[k]; };
    if (b.clamped || c.interpolation == Interpolation::step) return value(b.k);
    if (!cubic) return lerp(c.values[b.k], c.values[b.k + 1], b.u);
    return hermite(value(b.k), c.values[3 * b.k + 2], c.values[3 * (b.k + 1)], value(b.k + 1), b.u, b.dt);
}

bool finite(double v) { return std::isfinite(v); }
bool finite(const glm::dvec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finite(const glm::dquat& q) { return finite(q.w) && finite(q.x) && finite(q.y) && finite(q.z); }

template <class T>
void validate_channel(const KeyChannel<T>& c, const std::string& where, const char* path) {
    const Location loc{{}, {}, {}, where + ", " + path};
    const std::size_t per_key = c.interpolation == Interpolation::cubic_spline ? 3 : 1;
    if (c.values.size() != c.times.size() * per_key)
        throw Error(loc, std::to_string(c.times.size()) + " key times but " + std::to_string(c.values.size()) +
                             " values (expected " + std::to_string(c.times.size() * per_key) + ")");
    for (std::size_t k = 0; k < c.times.size(); ++k) {
        if (!finite(c.times[k])) throw Error(loc, "key " + std::to_string(k) + " has a non-finite time");
        if (k > 0 && !(c.times[k] > c.times[k - 1]))
            throw Error(loc, "key times must increase (key " + std::to_string(k) + " at " + std::to_string(c.times[k]) +
                                 " after " + std::to_string(c.times[k - 1]) + ")");
    }
    for (std::size_t i = 0; i < c.values.size(); ++i)
        if (!finite(c.values[i])) throw Error(loc, "value " + std::to_string(i) + " is not finite");
}

} // namespace

glm::dvec3 evaluate(const KeyChannel<glm::dvec3>& channel, double t) {
    return evaluate_channel(channel, t,
                            [](const glm::dvec3& a, const glm::dvec3& b, double u) { return a + (b - a) * u; });
}

glm::dquat evaluate(const KeyChannel<glm::dquat>& channel, double t) {
    const glm::dquat q = evaluate_channel(channel, t, slerp_shortest);
    const double n = glm::length(q);
    return n > 0.0 ? q / n : glm::dquat(1, 0, 0, 0);
}

double RawClip::duration() const {
    double d = 0.0;
    for (const RawJointTrack& track : tracks) {
        if (!track.translation.empty()) d = std::max(d, track.translation.times.back());
        if (!track.rotation.empty()) d = std::max(d, track.rotation.times.back());
        if (!track.scale.empty()) d = std::max(d, track.scale.times.back());
    }
    for (const RawWeightsTrack& w : weights)
        if (!w.times.empty()) d = std::max(d, w.times.back());
    return d;
}

void RawClip::validate(const Skeleton& skeleton) const {
    for (const RawJointTrack& track : tracks) {
        if (track.joint >= skeleton.joints.size())
            throw Error(Location{{}, {}, {}, "animation '" + name + "'"},
                        "channel targets joint " + std::to_string(track.joint) + " but the skeleton has " +
                            std::to_string(skeleton.joints.size()) + " joints");
        const std::string where = "animation '" + name + "', joint '" + skeleton.joints[track.joint].name + "'";
        validate_channel(track.translation, where, "translation");
        validate_channel(track.rotation, where, "rotation");
        validate_channel(track.scale, where, "scale");
    }
    for (const RawWeightsTrack& w : weights) {
        const std::size_t per_key = w.interpolation == Interpolation::cubic_spline ? 3 : 1;
        if (w.values.size() != w.times.size() * w.target_count * per_key)
            throw Error(Location{{}, {}, {}, "animation '" + name + "', weights of node '" + w.node + "'"},
                        "value count does not match key count × morph targets");
    }
}

void evaluate(const RawClip& clip, const Skeleton& skeleton, double t, std::span<Transform> pose) {
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
        pose[j] = skeleton.joints[j].rest;
    for (const RawJointTrack& track : clip.tracks) {
        Transform& out = pose[track.joint];
        if (!track.translation.empty()) out.translation = evaluate(track.translation, t);
        if (!track.rotation.empty()) out.rotation = evaluate(track.rotation, t);
        if (!track.scale.empty()) out.scale = evaluate(track.scale, t);
    }
}

Clip::Clip(std::string clip_name, std::size_t joint_count, std::size_t frame_count, double rate)
    : Clip(std::move(clip_name), joint_count, frame_count, rate, {}) {}

Clip::Clip(std::string clip_name, std::size_t joint_count, std::size_t frame_count, double rate,
           std::vector<Transform> storage)
    : name(std::move(clip_name)), rate_hz(rate), joint_count_(joint_count), frame_count_(frame_count),
      frames_(std::move(storage)) {
    frames_.resize(frame_count * joint_count);
}

std::vector<Transform> Clip::release_frames() {
    joint_count_ = 0;
    frame_count_ = 0;
    return std::exchange(frames_, {});
}

Clip build_clip(const RawClip& raw, const Skeleton& skeleton, double rate_hz) {
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
        throw Error(Location{{}, {}, {}, "animation '" + raw.name + "'"}, "sampling rate must be positive");
    raw.validate(skeleton);
    const double duration = raw.duration();
    Clip clip = uniform_clip(raw.name, skeleton.joints.size(), duration, rate_hz);
    clip.weights = raw.weights;
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        const double t = f + 1 == clip.frame_count() ? duration : double(f) / clip.rate_hz;
        evaluate(raw, skeleton, t, clip.frame(f));
    }
    return clip;
}

Clip uniform_clip(std::string name, std::size_t joint_count, double duration, double rate_hz) {
    const double intervals = std::ceil(duration * rate_hz - 1e-9);
    const std::size_t frame_count = static_cast<std::size_t>(std::max(intervals, 0.0)) + 1;
    return {std::move(name), joint_count, frame_count, frame_count > 1 ? double(frame_count - 1) / duration : rate_hz};
}

void sample(const Clip& clip, double t, std::span<Transform> pose) {
    if (clip.frame_count() == 0) return;
    const double x = std::clamp(t * clip.rate_hz, 0.0, double(clip.frame_count() - 1));
    const std::size_t f = std::min(static_cast<std::size_t>(x), clip.frame_count() - 1);
    const double u = x - double(f);
    const std::span<const Transform> a = clip.frame(f);
    if (f + 1 >= clip.frame_count() || u <= 0.0) {
        std::copy(a.begin(), a.end(), pose.begin());
        return;
    }
    const std::span<const Transform> b = clip.frame(f + 1);
    for (std::size_t j = 0; j < clip.joint_count(); ++j)
        pose[j] = interpolate(a[j], b[j], u);
}

} // namespace smd::animation
