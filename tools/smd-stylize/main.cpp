// smd-stylize: a neutral animation in, its Laban Time / Weight version out (thesis §5.4.3), as a
// .glb with the character's body (carried from glTF, or bone capsules for BVH).
#include "tool_support.hpp"

#include <smd/animation/attachments.hpp>
#include <smd/animation/character_file.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/stages.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>

int main(int argc, char** argv) {
    CLI::App app{"Stylize an animation with the Laban Time and Weight modifiers and write it as .glb.\n"
                 "Time: +1 Sudden, -1 Sustained; Weight: +1 Strong, -1 Light; 0 leaves it neutral.\n"
                 "Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-stylize"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string input, animation, character, stages_path, partition_path, output;
    double time = 0.0, weight = 0.0;
    bool full = false;
    smd::animation::StylizeParams params;
    app.add_option("INPUT", input, "animated character: .glb, .gltf or .bvh")->required();
    app.add_option("-a,--animation", animation, "animation to stylize")->required();
    app.add_option("-t,--time", time, "Laban Time L_t in [-1, 1]")->capture_default_str()->check(CLI::Range(-1.0, 1.0));
    app.add_option("-w,--weight", weight, "Laban Weight L_w in [-1, 1]")
        ->capture_default_str()
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--stages", stages_path,
                   "stage annotations (smd-stages/1); default: INPUT's .stages.json beside it when it has the "
                   "animation, else extracted (5.3.2)");
    app.add_option("--partition", partition_path, "spine override (smd-partition/1); default: found by name");
    app.add_flag("--full-scale", full, "Weight scales every bone, not only spine and primary ones");
    app.add_option("--character", character, "glTF character to use (default: the first)");
    app.add_option("--fps", params.rate_hz, "output frame rate")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("-o,--output", output, ".glb to write")->required();

    return smd::tools::run(app, argc, argv, [&] {
        namespace a = smd::animation;
        const a::CharacterFile file = a::read_character_file(input, character);
        const a::Clip neutral = smd::tools::within_file(
            file.file, [&] { return a::build_clip(a::find_clip(file, animation), file.skeleton, params.rate_hz); });
        std::optional<a::Stages> manual;
        const std::filesystem::path beside = std::filesystem::path(input).replace_extension(".stages.json");
        if (stages_path.empty() && std::filesystem::exists(beside)) {
            const a::StageFile beside_file = a::read_stages(beside.string());
            if (const a::Stages* found = beside_file.find(animation)) manual = *found;
        }
        if (!stages_path.empty()) {
            const a::StageFile stage_file = a::read_stages(stages_path);
            const a::Stages* found = stage_file.find(animation);
            if (!found)
                throw smd::Error(smd::Location{stages_path, {}, {}, {}}, "has no stages for '" + animation + "'");
            manual = *found;
        }
        const a::Stages stages =
            smd::tools::within_file(file.file, [&] { return a::resolve_stages(neutral, file.skeleton, manual); });
        a::SkeletonPartition partition =
            partition_path.empty()
                ? smd::tools::within_file(file.file, [&] { return a::partition_skeleton(file.skeleton); })
                : a::partition_skeleton(file.skeleton, a::read_partition_override(partition_path));
        partition.attachments = a::find_attachments(file, partition); // helpers follow the reshaped body
        params.weight_scale = full ? a::ScaleMode::full : a::ScaleMode::partial;
        const a::StylizedClip out = smd::tools::within_file(file.file, [&] {
            return a::stylize(neutral, file.skeleton, partition, stages, time, weight, params);
        });
        a::GltfOutput gltf;
        gltf.characters.push_back(a::output_character(file));
        std::ostringstream extras;
        extras << "{\"stylized\":{\"time\":" << time << ",\"weight\":" << weight << ",\"stages\":[";
        for (std::size_t k = 0; k < out.stages.ends.size(); ++k)
            extras << (k ? "," : "") << out.stages.ends[k];
        extras << "]}}";
        gltf.characters.back().animations.push_back({out.clip, extras.str()});
        const a::WriteReport report = a::write_glb(gltf, output);
        if (report.repaired_vertices > 0)
            std::cerr << "smd-stylize: note: renormalized the skin weights of " << report.repaired_vertices
                      << " vertices of " << file.file << "\n";
        return smd::tools::kExitOk;
    });
}
