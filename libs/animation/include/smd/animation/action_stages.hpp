#pragma once
// The five stages of an action (thesis §2.1.2, Fig. 2.2: preparation, anticipation, execution,
// follow-through, transition) and `Stages`, their end times over a clip: the one type the rig's
// keyframe clips, stage extraction and files, the §5.4 operators and Laban modifiers, transitions
// and sequence transfer share.

#include <smd/error.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

namespace smd::animation {

enum class ActionStage { preparation, anticipation, execution, follow_through, transition };
inline constexpr std::size_t action_stage_count = 5;
const char* to_string(ActionStage stage) noexcept;
// The stage's position in ActionStage order (0 for the preparation), for per-stage arrays.
constexpr std::size_t stage_index(ActionStage stage) noexcept { return static_cast<std::size_t>(stage); }

// Where a clip's stages came from: read from the clip's motion, or given by hand.
enum class StageSource : std::uint8_t { computed, manual };
const char* to_string(StageSource source) noexcept;

struct Stages {
    // End time (s from the clip's start) of each stage in ActionStage order, non-decreasing, the last
    // the clip's duration; a stage may be empty (its end equals the previous one).
    std::array<double, action_stage_count> ends{};
    StageSource source = StageSource::computed;

    Stages() = default;
    explicit Stages(const std::array<double, action_stage_count>& stage_ends, StageSource from = StageSource::computed)
        : ends(stage_ends), source(from) {}

    double duration() const { return ends.back(); }
    double start(ActionStage stage) const;
    double end(ActionStage stage) const { return ends[stage_index(stage)]; }
    double length(ActionStage stage) const { return end(stage) - start(stage); }
    bool empty(ActionStage stage) const { return !(end(stage) > start(stage)); }
    // The stage whose half-open interval [start, end) holds t; empty stages hold nothing. Times
    // before 0 belong to the first non-empty stage, times from the duration on to the last
    // non-empty one; when every stage is empty (a clip of one frame), execution.
    ActionStage stage_at(double t) const;
    // Throws smd::Error at `location`, naming the stage, for a non-finite or negative end or one
    // before the previous stage's end.
    void validate(const Location& location = {}) const;
};

bool operator==(const Stages& a, const Stages& b);

} // namespace smd::animation
