#pragma once
// Effort-labelled gestures made from real motion (issue 20): a motion-capture clip cut into gesture
// windows, each played with Laban Time and Weight by one of two renderings, so that the Laban
// classifiers can be trained and evaluated on motion that looks like people's, not only on the
// generator's curves:
//   modifiers  the thesis's own §5.4.3 Time and Weight modifiers (laban_modifiers.hpp), on the
//              window's extracted stages;
//   kinematic  an independent reading of the Effort definitions (§4.3: Time is the urgency of the
//              motion, Weight its force), built from none of §5.4.3's operators: Sudden plays the
//              window in 0.57 of its time, bunched into a burst (a sigmoid time warp), Sustained in
//              1.74 of it at an even pace along its arc; Strong turns every joint 1.35 times as far
//              from the window's mean pose and sharpens the speed profile (fast parts faster, slow
//              ones slower), Light turns them 0.7 times as far, smooths them (Gaussian, 80 ms) and
//              evens the pace.
// Decisions: docs/decisions.md#effort-labelled-motion-capture.

#include <smd/animation/clip.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/skeleton.hpp>

#include <glm/mat4x4.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace smd::animation {

enum class EffortRendering : std::uint8_t { modifiers, kinematic };
const char* to_string(EffortRendering rendering) noexcept;
// "modifiers" or "kinematic"; throws smd::Error naming the text otherwise.
EffortRendering parse_effort_rendering(std::string_view text);

struct GestureWindowParams {
    double seconds = 1.6; // each window's length (consecutive, not overlapping)
    // A window is a gesture when the joint travels at least this fraction of the character's rest
    // height along its path in it (a still hand is not one).
    double min_path_fraction = 0.15;
};

// The gesture windows of a clip for one joint, as inclusive frame ranges, in order.
std::vector<std::pair<std::size_t, std::size_t>> gesture_windows(const Clip& clip, const Skeleton& skeleton,
                                                                 const glm::dmat4& placement, std::size_t joint,
                                                                 const GestureWindowParams& params = {});

// Frames [first, last] of a clip as a clip of its own (same rate).
Clip clip_window(const Clip& clip, std::size_t first, std::size_t last);

// The window played with Time `time` and Weight `weight` (each −1, 0 or +1; +1 Sudden, +1 Strong) by
// `rendering`, sampled at `rate_hz`. 0 leaves a factor as performed.
Clip render_effort(const Clip& window, const Skeleton& skeleton, const SkeletonPartition& partition, double time,
                   double weight, EffortRendering rendering, double rate_hz);

} // namespace smd::animation
