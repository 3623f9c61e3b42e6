// smd-character: builds one of the project's characters (data/characters/<name>/: rig.json and the
// *.clip.json keyframe clips of the folder it names, clips/ by default) into the .glb the action
// library points at, and the stages file of its clips; `smd-character map CHARACTER` prints how a
// character plays a library (its own clips matched by name, the others retargeted) as a library
// the user can edit, and the humanoid bones it found.
#include "tool_support.hpp"

#include <smd/animation/action_clips.hpp>
#include <smd/animation/character_build.hpp>
#include <smd/animation/retarget.hpp>
#include <smd/io.hpp>
#include <smd/library_paths.hpp>

#include <filesystem>
#include <iostream>

namespace {

namespace a = smd::animation;
namespace fs = std::filesystem;

// The library `character` plays, as smd-transfer --character would play it: each action's clip
// the character's own animation when it has one (by the entry's name, or named like the action),
// else the entry as it is (its clip is retargeted from the file it names), else none (a default
// plays). Paths relative to `output`'s folder.
smd::Library mapped_library(const smd::Library& library, const std::string& library_path,
                            const a::ActionClipSet& set, const std::string& character, const std::string& output) {
    smd::Library out = smd::rebase_library_paths(library, library_path, output);
    const fs::path dir = output == "-" ? fs::current_path() : fs::absolute(fs::path(output)).parent_path();
    std::error_code ec;
    fs::path file = fs::relative(fs::absolute(character), dir, ec);
    if (ec || file.empty()) file = fs::absolute(character);
    for (smd::ActionSpec& action : out.actions) {
        const auto it = set.clips.find(action.name);
        const auto origin = set.origin.find(action.name);
        if (set.fallbacks.count(action.name) || it == set.clips.end()) {
            action.clip.reset(); // plays a default of its kind
        } else if (origin == set.origin.end() || origin->second == "own") {
            action.clip = smd::ClipRef{file.lexically_normal().generic_string(), it->second.clip_name};
        } // else retargeted: the entry stays as it is
    }
    return out;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Build a character (.glb) from its rig and keyframe clips, and write their stages;\n"
                 "or, with 'map', print how a character plays an action library.\n"
                 "Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-character"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string folder, output, stages;
    a::CharacterBuildParams params;
    app.add_option("FOLDER", folder, "character folder: rig.json, and clips/ or the folder the rig names")
        ->check(CLI::ExistingDirectory);
    app.add_option("-o,--output", output, ".glb to write");
    app.add_option("--stages", stages, "stages file (smd-stages/1) to write as well");
    app.add_option("--fps", params.rate_hz, "sampling rate of the animations")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);

    std::string character, library_path, map_output = "-", character_name;
    CLI::App* map = app.add_subcommand(
        "map", "print how CHARACTER plays the library: an smd-library/1 naming its own clips (matched by name) "
               "and, for the rest, the entries whose clips are retargeted onto it; the choices on stderr");
    map->add_option("CHARACTER", character, "character file (.glb, .gltf or .bvh)")->required()->check(CLI::ExistingFile);
    map->add_option("-l,--library", library_path, "action library (default: the bundled one)");
    map->add_option("--character-name", character_name, "glTF character within the file (default: the first)");
    map->add_option("-o,--output", map_output, "library to write; - is standard output")->capture_default_str();
    app.require_subcommand(0, 1);
    app.callback([&] {
        if (map->parsed()) return;
        if (folder.empty()) throw CLI::RequiredError("FOLDER");
        if (output.empty()) throw CLI::RequiredError("--output");
    });

    return smd::tools::run(app, argc, argv, [&] {
        if (map->parsed()) {
            const std::string path =
                library_path.empty() ? smd::tools::bundled_data("actions/default.library.json") : library_path;
            const smd::Library library = smd::read_library(path);
            a::ActionClipOptions options;
            options.character_file = character;
            options.character_name = character_name;
            options.scale = 0.0; // as smd-transfer sizes it
            const a::ActionClipSet set = a::load_action_clips(library, path, options);
            for (const smd::ActionSpec& action : library.actions) {
                const auto it = set.clips.find(action.name);
                const auto origin = set.origin.find(action.name);
                std::cerr << "  " << action.name << ": ";
                if (const auto f = set.fallbacks.find(action.name); f != set.fallbacks.end())
                    std::cerr << f->second << "\n";
                else if (origin == set.origin.end() || origin->second == "own")
                    std::cerr << "its own '" << it->second.clip_name << "'\n";
                else
                    std::cerr << "'" << it->second.clip_name << "' retargeted from " << smd::display_name(origin->second)
                              << "\n";
            }
            std::string why;
            if (const auto humanoid = a::find_humanoid(set.rig.skeleton, set.rig.partition, &why)) {
                const auto& joints = set.rig.skeleton.joints;
                std::cerr << "  bones: pelvis " << joints[humanoid->pelvis].name << ", spine";
                for (const std::size_t j : humanoid->spine)
                    std::cerr << " " << joints[j].name;
                std::cerr << ", head " << joints[humanoid->head].name;
                for (std::size_t side = 0; side < 2; ++side)
                    for (std::size_t b = 0; b < a::limb_bone_count; ++b)
                        if (const auto j = humanoid->limbs[side][b])
                            std::cerr << ", " << (side == 0 ? "left " : "right ") << a::to_string(a::LimbBone(b)) << " "
                                      << joints[*j].name;
                std::cerr << "\n";
            } else {
                std::cerr << "  not a humanoid (no clip is retargeted onto it): " << why << "\n";
            }
            for (const std::string& note : set.notes)
                std::cerr << "smd-character: " << note << "\n";
            for (const std::string& w : set.warnings)
                std::cerr << "smd-character: warning: " << w << "\n";
            smd::write_library(mapped_library(library, path, set, character, map_output), map_output);
            return smd::tools::kExitOk;
        }
        const a::CharacterSources sources = a::read_character_sources(folder);
        const a::BuiltCharacter built = a::build_character(sources.name, sources.rig, sources.clips, params);
        const a::WriteReport report = a::write_glb(built.gltf, output);
        if (!stages.empty()) a::write_stages(built.stages, stages);
        std::cerr << "smd-character: " << output << ": " << sources.clips.size() << " clips, " << report.bytes
                  << " bytes\n";
        return smd::tools::kExitOk;
    });
}
