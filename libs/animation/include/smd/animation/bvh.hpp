#pragma once
// BVH (Biovision Hierarchy) motion capture files: reading a HIERARCHY + MOTION document into a
// Skeleton and a RawClip, and writing a Skeleton + Clip back as BVH text. Readers throw smd::Error
// naming the file and the line; writers are atomic (io.hpp).
//
// Conventions (rotation order: "Zrotation Xrotation Yrotation" is R = Rz·Rx·Ry on column vectors,
// degrees in the file; position channels; End Sites; units, guess_bvh_scale without a scale; frame
// counts): docs/decisions.md#bvh; the reasons are in bvh.cpp.

#include <smd/animation/clip.hpp>
#include <smd/animation/skeleton.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::animation {

enum class BvhChannel : std::uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

// "Xposition", …, "Zrotation".
const char* to_string(BvhChannel channel) noexcept;

// How one skeleton joint appears in a BVH file.
struct BvhJointLayout {
    std::vector<BvhChannel> channels; // in file order; each channel at most once
    bool end_site = false;            // an "End Site" block: a leaf with a parent and no channels
};

struct BvhDocument {
    Skeleton skeleton;                  // parents-first (file order), rest = OFFSET × scale, identity rotation
    std::vector<BvhJointLayout> layout; // one per skeleton joint
    double frame_time = 0.0;            // seconds, > 0
    std::size_t frame_count = 0;        // the "Frames:" count
    double scale = 0.01;                // metres per file unit used on import
    // LINEAR keys at f × frame_time: a rotation channel for every joint with rotation channels, a
    // translation channel for every joint with position channels; End Sites have none.
    RawClip clip;
    // Located, human-readable notes on what was tolerated (frame lines beyond the declared count).
    std::vector<std::string> warnings;
};

struct BvhReadOptions {
    // Metres per file unit; unset: guess_bvh_scale of the rest pose's extent.
    std::optional<double> scale;
    // Frame lines after the "Frames:" count are an error instead of being ignored with a warning.
    bool strict_frame_count = false;
};

// The scale for a skeleton whose rest pose (End Sites included) spans `extent` file units along its
// largest bounding-box side: the candidate unit among metres (1), centimetres (0.01), millimetres
// (0.001), inches (0.0254) and CMU cgspeed units (inches / 0.45 ≈ 0.05644 m) that makes the figure
// closest to 1.7 m tall (nearest in log scale). 0.01 when the extent is not positive and finite.
double guess_bvh_scale(double extent);

// `source` names the document in error messages (a path, or "<stdin>").
BvhDocument parse_bvh(std::string_view text, const std::string& source, const BvhReadOptions& options = {});
BvhDocument read_bvh(const std::string& path, const BvhReadOptions& options = {});

// The document's motion sampled at its own rate (1 / frame_time): one Clip frame per BVH frame.
Clip to_clip(const BvhDocument& document);

struct BvhWriteOptions {
    double scale = 0.01; // metres per file unit: the default writes centimetres
    // One entry per joint; empty: default_bvh_layout(skeleton, clip).
    std::vector<BvhJointLayout> layout;
};

// The layout used when none is given: roots get "Xposition Yposition Zposition Zrotation Xrotation
// Yrotation"; other joints "Zrotation Xrotation Yrotation", plus the three position channels first
// when their translation leaves the rest value in some frame (so that nothing is lost); leaves whose
// local transform is the rest translation with identity rotation in every frame become End Sites.
std::vector<BvhJointLayout> default_bvh_layout(const Skeleton& skeleton, const Clip& clip);

// BVH text of the clip (frame time 1 / clip.rate_hz) on the skeleton. Numbers are written in the
// shortest form that reads back to the same double, so parse_bvh(format_bvh(…)) with the same scale
// reproduces every pose the layout can express (rotations to rounding, translations of joints with
// position channels). Rest rotations and scales are not representable in BVH and are dropped.
// Throws smd::Error for a clip that does not fit the skeleton, an invalid layout or non-finite values.
std::string format_bvh(const Skeleton& skeleton, const Clip& clip, const BvhWriteOptions& options = {});
void write_bvh(const Skeleton& skeleton, const Clip& clip, const std::string& path,
               const BvhWriteOptions& options = {});

} // namespace smd::animation
