#pragma once
// Animation clips. A RawClip holds keyframes as they come from a file (per-joint translation,
// rotation and scale channels, each LINEAR, STEP or CUBICSPLINE, glTF §3.11); build_clip samples it
// to a uniform rate into a compact, immutable Clip that every operator works on (DESIGN §6.6,
// after ozz-animation's RawAnimation → Animation).

#include <smd/animation/skeleton.hpp>
#include <smd/animation/transform.hpp>

#include <span>
#include <string>
#include <vector>

namespace smd::animation {

enum class Interpolation { linear, step, cubic_spline };

// One channel. For cubic_spline, values holds three entries per key (in-tangent, value,
// out-tangent) exactly as glTF stores them; otherwise one per key.
template <class T>
struct KeyChannel {
    Interpolation interpolation = Interpolation::linear;
    std::vector<double> times;
    std::vector<T> values;
    bool empty() const { return times.empty(); }
};

struct RawJointTrack {
    std::size_t joint = 0; // index into the skeleton
    KeyChannel<glm::dvec3> translation;
    KeyChannel<glm::dquat> rotation;
    KeyChannel<glm::dvec3> scale;
};

// Morph-target weights of one node, passed through unchanged (never stylized).
struct RawWeightsTrack {
    std::string node; // node name in the source file
    std::size_t target_count = 0;
    Interpolation interpolation = Interpolation::linear;
    std::vector<double> times;
    std::vector<double> values; // times.size() × target_count (× 3 for cubic_spline)
};

struct RawClip {
    std::string name;
    std::vector<RawJointTrack> tracks;
    std::vector<RawWeightsTrack> weights;
    // Last key time over every channel (0 for a clip without keys).
    double duration() const;
    // Throws smd::Error naming the clip and the joint for unsorted or non-finite times, value
    // counts that do not match, or joint indices outside the skeleton.
    void validate(const Skeleton& skeleton) const;
};

// The value of one channel at time t (clamped to the first/last key); glTF semantics, with
// rotations interpolated by slerp_shortest and cubic quaternions normalized.
glm::dvec3 evaluate(const KeyChannel<glm::dvec3>& channel, double t);
glm::dquat evaluate(const KeyChannel<glm::dquat>& channel, double t);
// The local pose of the raw clip at time t; joints without a channel keep their rest value.
void evaluate(const RawClip& clip, const Skeleton& skeleton, double t, std::span<Transform> pose);

// Uniformly sampled clip: frame f is at time f / rate_hz. Its shape, joint_count() × frame_count(),
// is fixed when it is made: frames() always holds frame_count() × joint_count() transforms
// (frame-major), whose values stay editable. Name, rate and morph weights are plain members.
class Clip {
public:
    std::string name;
    double rate_hz = 30.0;
    std::vector<RawWeightsTrack> weights;

    // An empty clip: no joints, no frames.
    Clip() = default;
    // frame_count × joint_count identity transforms.
    Clip(std::string name, std::size_t joint_count, std::size_t frame_count, double rate_hz);
    // The same shape over storage a caller had (say, release_frames() of a clip it is done with),
    // its allocation reused: its first frame_count × joint_count values are the frames, padded with
    // identity transforms when it holds fewer.
    Clip(std::string name, std::size_t joint_count, std::size_t frame_count, double rate_hz,
         std::vector<Transform> storage);

    std::size_t joint_count() const { return joint_count_; }
    std::size_t frame_count() const { return frame_count_; }
    std::span<const Transform> frames() const { return frames_; }
    std::span<Transform> frames() { return frames_; }

    double duration() const { return frame_count_ < 2 ? 0.0 : double(frame_count_ - 1) / rate_hz; }
    std::span<const Transform> frame(std::size_t f) const { return {frames_.data() + f * joint_count_, joint_count_}; }
    std::span<Transform> frame(std::size_t f) { return {frames_.data() + f * joint_count_, joint_count_}; }
    const Transform& at(std::size_t f, std::size_t joint) const { return frames_[f * joint_count_ + joint]; }
    Transform& at(std::size_t f, std::size_t joint) { return frames_[f * joint_count_ + joint]; }

    // Hands the frame storage over, for another clip to reuse; the clip is left empty (no joints,
    // no frames), its name, rate and weights as they were.
    std::vector<Transform> release_frames();

private:
    std::size_t joint_count_ = 0;
    std::size_t frame_count_ = 0;
    std::vector<Transform> frames_; // frame-major
};

// Samples the raw clip at rate_hz from 0 to its duration; the last frame is placed exactly at the
// duration (the final interval may be shorter than 1 / rate_hz only when the duration is not a
// whole number of frames — then the frame count is rounded up and the rate adjusted so that
// frame_count − 1 intervals span the duration exactly). Validates first.
Clip build_clip(const RawClip& raw, const Skeleton& skeleton, double rate_hz);

// A clip shaped for uniform sampling of [0, duration] at about rate_hz, frames allocated (rest to
// be filled by the caller): ceil(duration · rate_hz) + 1 frames and the rate adjusted so that they
// span the duration exactly, as build_clip and the retiming operators produce.
Clip uniform_clip(std::string name, std::size_t joint_count, double duration, double rate_hz);

// The pose at time t (clamped), interpolating between the two neighbouring frames.
void sample(const Clip& clip, double t, std::span<Transform> pose);

} // namespace smd::animation
