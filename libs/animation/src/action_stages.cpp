// Stages: the five stage ends of a clip, their queries and their validation.
#include <smd/animation/action_stages.hpp>

#include <charconv>
#include <cmath>
#include <string>

namespace smd::animation {

namespace {

constexpr std::array<const char*, action_stage_count> kStageNames{"preparation", "anticipation", "execution",
                                                                  "follow_through", "transition"};

ActionStage stage_of(std::size_t k) { return static_cast<ActionStage>(k); }

// Shortest round-trip text of a number, for messages ("0.35", not "0.350000").
std::string number_text(double value) {
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return {buffer.data(), result.ptr};
}

} // namespace

const char* to_string(ActionStage stage) noexcept { return kStageNames[stage_index(stage)]; }

const char* to_string(StageSource source) noexcept {
    switch (source) {
    case StageSource::computed: return "computed";
    case StageSource::manual: return "manual";
    }
    return "?";
}

double Stages::start(ActionStage stage) const {
    const std::size_t k = stage_index(stage);
    return k == 0 ? 0.0 : ends[k - 1];
}

ActionStage Stages::stage_at(double t) const {
    for (std::size_t k = 0; k < action_stage_count; ++k)
        if (!empty(stage_of(k)) && t < ends[k]) return stage_of(k);
    for (std::size_t k = action_stage_count; k-- > 0;)
        if (!empty(stage_of(k))) return stage_of(k);
    return ActionStage::execution;
}

void Stages::validate(const Location& location) const {
    for (std::size_t k = 0; k < action_stage_count; ++k) {
        Location at = location;
        at.where += (at.where.empty() ? "\"" : ", \"") + std::string(kStageNames[k]) + "\"";
        const double e = ends[k];
        if (!std::isfinite(e)) throw Error(at, "end time is not finite");
        if (e < 0.0) throw Error(at, "end time " + number_text(e) + " is negative");
        if (k > 0 && e < ends[k - 1])
            throw Error(at, "end time " + number_text(e) + " comes before the end of \"" + kStageNames[k - 1] + "\" (" +
                                number_text(ends[k - 1]) + ")");
    }
}

bool operator==(const Stages& a, const Stages& b) { return a.ends == b.ends && a.source == b.source; }

} // namespace smd::animation
