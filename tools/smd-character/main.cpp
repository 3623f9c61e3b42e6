// smd-character: builds one of the project's characters (data/characters/<name>/: rig.json and the
// *.clip.json keyframe clips of the folder it names, clips/ by default) into the .glb the action
// library points at, and the stages file of its clips.
#include "tool_support.hpp"

#include <smd/animation/character_build.hpp>

#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"Build a character (.glb) from its rig and keyframe clips, and write their stages.\n"
                 "Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-character"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string folder, output, stages;
    smd::animation::CharacterBuildParams params;
    app.add_option("FOLDER", folder, "character folder: rig.json, and clips/ or the folder the rig names")
        ->required()
        ->check(CLI::ExistingDirectory);
    app.add_option("-o,--output", output, ".glb to write")->required();
    app.add_option("--stages", stages, "stages file (smd-stages/1) to write as well");
    app.add_option("--fps", params.rate_hz, "sampling rate of the animations")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);

    return smd::tools::run(app, argc, argv, [&] {
        namespace a = smd::animation;
        const a::CharacterSources sources = a::read_character_sources(folder);
        const a::BuiltCharacter built = a::build_character(sources.name, sources.rig, sources.clips, params);
        const a::WriteReport report = a::write_glb(built.gltf, output);
        if (!stages.empty()) a::write_stages(built.stages, stages);
        std::cerr << "smd-character: " << output << ": " << sources.clips.size() << " clips, " << report.bytes
                  << " bytes\n";
        return smd::tools::kExitOk;
    });
}
