// smd-laban features: a take segment's per-sample Laban signals (as fit-hmm's sequence data) or its
// statistics (§4.3, §4.4.1), as JSON.
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/features.hpp>

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>

namespace smd::laban_tool {

namespace {

using namespace smd::laban;

struct FeatureOptions {
    std::string take, track, sets = "all", output = "-";
    std::optional<std::size_t> first, last;
    bool stats = false;
};

int features(const FeatureOptions& o) {
    if (o.first.has_value() != o.last.has_value()) return usage("features needs both --first and --last, or neither");
    const smd::Take take = smd::read_any_take(o.take);
    const std::string name = smd::display_name(o.take);
    const smd::Track& track = smd::select_track(take, o.track, name);
    const unsigned sets = parse_feature_sets(o.sets);
    const std::size_t first = o.first.value_or(0), last = o.last.value_or(track.empty() ? 0 : track.size() - 1);
    nlohmann::ordered_json j;
    j["take"] = name;
    j["track"] = track.id;
    j["first"] = first;
    j["last"] = last;
    if (o.stats) {
        const std::vector<double> values =
            smd::tools::within_file(name, [&] { return segment_statistics(track, first, last, sets); });
        j["sets"] = format_feature_sets(sets);
        j["names"] = statistic_names(sets);
        j["statistics"] = values;
    } else {
        const Sequence s = smd::tools::within_file(name, [&] { return feature_sequence(track, first, last, sets); });
        j["sets"] = format_feature_sets(sets);
        j["names"] = signal_names(sets);
        // The {"sequences": ...} data format of fit-hmm: one sequence, frames × signals.
        nlohmann::ordered_json frames = nlohmann::ordered_json::array();
        for (std::size_t t = 0; t < s.frames; ++t)
            frames.push_back(std::vector<double>(s.frame(t), s.frame(t) + s.dimension));
        j["sequences"] = nlohmann::ordered_json::array({frames});
    }
    smd::write_text_atomic(o.output, j.dump() + "\n");
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_features(CLI::App& app) {
    auto o = std::make_shared<FeatureOptions>();
    CLI::App* cmd = app.add_subcommand("features", "per-sample Laban signals (or the 50 statistics) of a take");
    cmd->add_option("TAKE", o->take, "take or stream; - reads standard input")->required();
    cmd->add_option("--track", o->track, "track (default: the only one)");
    cmd->add_option("--first", o->first, "first sample of the segment (inclusive)");
    cmd->add_option("--last", o->last, "last sample of the segment (inclusive)");
    cmd->add_option("--sets", o->sets, "feature sets: euclidean, equi-affine, moving-frame joined by +, or all")
        ->capture_default_str();
    cmd->add_flag("--stats", o->stats,
                  "write the segment statistics (mean, std) of the --sets signals instead (50 with all)");
    cmd->add_option("-o,--output", o->output, "file to write; - is standard output")->capture_default_str();
    return {cmd, [o] { return features(*o); }};
}

} // namespace smd::laban_tool
