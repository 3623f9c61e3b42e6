// smd-transfer: a doodle in, an animated scene out (thesis ch. 5). Each track of the take becomes a
// character playing the sequence of its recognized actions along the doodle's ground-projected path
// (smd::animation::transfer_scene); this file reads the options and the inputs, cast.cpp chooses
// each track's character.
#include "cast.hpp"
#include "tool_support.hpp"

#include <smd/action_times.hpp>
#include <smd/animation/scene_transfer.hpp>
#include <smd/io.hpp>
#include <smd/laban/model.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/story/placement.hpp>

#include <cmath>
#include <iostream>
#include <utility>

namespace a = smd::animation;

int main(int argc, char** argv) {
    CLI::App app{"Transfer a doodle to an animated scene (.glb): each track's actions are played by a\n"
                 "character along the doodle's ground-projected path (thesis ch. 5). Recognizes the take\n"
                 "first when no action list is given. Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-transfer"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string take_path, actions_path, library_path, ground_path, output, facing = "path", apex = "alpha";
    std::string laban_path = "default", interactions = "default", placement_time = "wait";
    bool neutral = false, quiet = false;
    a::SceneParams scene; // what transfer_scene is asked for
    a::SequenceParams& params = scene.sequence;
    a::ActionClipOptions clip_options;
    std::vector<std::string> character_values;
    app.add_option("TAKE", take_path, "take or stream (smd-take/1, smd-stream/1); - reads standard input")->required();
    app.add_option("-a,--actions", actions_path, "action list (smd-actions/1); default: recognize the take");
    app.add_option("-l,--library", library_path, "action library (default: the bundled default library)");
    app.add_option("-g,--ground", ground_path, "ground mesh (.glb/.gltf; default: the plane y = 0)");
    app.add_option("--fps", clip_options.fps, "output frame rate")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 240.0));
    app.add_option("--facing", facing, "character heading: path (the path's tangent) or prop (the prop's heading)")
        ->capture_default_str()
        ->check(CLI::IsMember({"path", "prop"}));
    app.add_option("--jump-apex", apex,
                   "jump height: alpha (Hermite tangents alpha*|e-s|) or doodle (the doodle's own apex)")
        ->capture_default_str()
        ->check(CLI::IsMember({"alpha", "doodle"}));
    app.add_option("--alpha", params.trajectory.alpha, "Hermite tangent factor of jumps")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 20.0));
    app.add_option("--transition", params.transition_window, "blend window at each action boundary, s")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 2.0));
    app.add_option("--max-turn-rate", params.max_turn_rate,
                   "fastest a character turns on the spot where its facing steps at a boundary, rad/s (0: the "
                   "blend window's pace, however fast)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    app.add_flag("--enforce-positioning", params.enforce_positioning,
                 "in-place actions end with a walk to where the doodle went (5.2), instead of shifting the rest back");
    app.add_option("--interactions", interactions,
                   "how the list's interactions play (6.2.2): contacts (method 2: the clips adapted so that each "
                   "interaction's contacts hold), placement (method 1: the other roles first walk to where the "
                   "library places them by role 0, then contacts), synchronized (each role's clip as it is), or "
                   "default (each interaction's library method, else contacts)")
        ->capture_default_str()
        ->check(CLI::IsMember({"default", "contacts", "placement", "synchronized"}));
    app.add_option("--placement-time", placement_time,
                   "method 1's walks: wait (inserted; every later action starts 2 x the walk later, the other "
                   "tracks wait) or shorten (the walks take the start and end of the interaction itself)")
        ->capture_default_str()
        ->check(CLI::IsMember({"wait", "shorten"}));
    app.add_flag("--neutral", neutral, "ignore the efforts (no Laban stylization)");
    app.add_option("--laban", laban_path,
                   "without --actions: the Laban model that reads each recognized segment's Effort (smd-laban/1); "
                   "'default' is the bundled data/laban/default.laban.json, 'none' leaves the segments neutral")
        ->capture_default_str();
    app.add_option("--character", character_values,
                   "FILE: the character file every track plays (default: each track's \"character\", a bundled "
                   "name or a file beside the take, else the library's clips' file); TRACK=FILE: the one "
                   "track's (repeatable)")
        ->allow_extra_args(false);
    app.add_option("--character-name", clip_options.character_name,
                   "glTF character within each character file (default: the first)");
    app.add_option("--partition", clip_options.partition_file, "spine override (smd-partition/1), every character");
    std::string scale = "auto";
    app.add_option("--scale", scale,
                   "the characters' size in the scene: their files' units times S, or auto (kept when "
                   "its joints span 0.3-2.2 m, else sized to 1.7 m, with a warning)")
        ->capture_default_str()
        ->check([](const std::string& v) -> std::string {
            if (v == "auto") return "";
            try {
                std::size_t used = 0;
                const double x = std::stod(v, &used);
                if (used == v.size() && x > 0.0 && std::isfinite(x)) return "";
            } catch (const std::exception&) {
            }
            return "'" + v + "' is neither auto nor a positive number";
        });
    app.add_flag("--debug-curves", scene.debug_curves, "also write the doodle and the transferred path as line strips");
    app.add_flag("-q,--quiet", quiet, "no progress or timing on stderr");
    app.add_option("-o,--output", output, ".glb to write")->required();

    smd::tools::CharacterChoices choices;
    // At the end of parsing, so that a malformed --character is a usage error (exit 2).
    app.callback([&] {
        choices = smd::tools::parse_character_choices(character_values);
        clip_options.scale = scale == "auto" ? 0.0 : std::stod(scale);
    });

    return smd::tools::run(app, argc, argv, [&] {
        const smd::tools::Stopwatch watch("smd-transfer", smd::tools::progress_wanted(quiet));
        params.trajectory.facing = facing == "prop" ? a::Facing::prop : a::Facing::path;
        params.trajectory.apex = apex == "doodle" ? a::JumpApex::doodle : a::JumpApex::alpha;
        params.stylize = !neutral;

        const smd::Take take = smd::read_any_take(take_path);
        if (library_path.empty()) library_path = smd::tools::bundled_data("actions/default.library.json");
        const smd::Library library = smd::read_library(library_path);
        const smd::tools::Cast cast({&take, take_path, &library, library_path, choices, clip_options});
        std::vector<std::string> warnings = cast.warnings();
        watch.stamp("clips loaded (" + std::to_string(cast.character_count()) + " character file" +
                    (cast.character_count() == 1 ? ")" : "s)"));
        smd::ActionList actions;
        std::string actions_file = actions_path;
        if (actions_path.empty()) {
            // Interactions' distances are read in the scene: each track's character's own size.
            smd::recognition::RecognizeOptions recognize_options;
            recognize_options.context.radius = cast.radii(take);
            actions = smd::recognition::recognize(take, library, recognize_options);
            actions_file = "(recognized from " + smd::display_name(take_path) + ")";
            watch.stamp("recognized");
            if (laban_path != "none" && !neutral) {
                const smd::laban::LabanModel model = smd::laban::read_laban_model(
                    smd::tools::laban_model_file("--laban", laban_path, {"default", "none"}));
                smd::tools::within_file(smd::display_name(take_path),
                                        [&] { return smd::laban::classify_actions(model, take, actions); });
                watch.stamp("classified efforts");
            }
        } else {
            // The samples decide a segment's times (docs/formats.md): stale t0 / t1 are corrected, with a warning.
            smd::AlignedActions aligned = smd::align_action_times(
                smd::read_actions(actions_path), take, smd::display_name(actions_path), smd::display_name(take_path));
            actions = std::move(aligned.actions);
            warnings.insert(warnings.end(), aligned.warnings.begin(), aligned.warnings.end());
        }

        a::Ground ground;
        if (!ground_path.empty())
            ground = a::ground_for_take(a::read_ground(ground_path), take, smd::display_name(ground_path), warnings);
        scene.interactions = library.interactions;
        scene.interaction_method =
            interactions == "synchronized" ? a::InteractionMethod::synchronized : a::InteractionMethod::contacts;
        scene.take_name = smd::display_name(take_path);
        scene.actions_source = actions_file;
        const smd::Take* played_take = &take;
        const smd::ActionList* played_actions = &actions;
        smd::story::Placement placed;
        if (interactions == "default" || interactions == "placement") {
            // Method 1 (6.2.2): the interactions to place walk their movers into place first.
            smd::story::PlacementParams placement;
            placement.all = interactions == "placement";
            placement.time =
                placement_time == "shorten" ? smd::story::PlacementTime::shorten : smd::story::PlacementTime::wait;
            placed = smd::tools::within_file(actions_file, [&] {
                return smd::story::place_interactions(take, actions, library, cast.scene_cast(), ground, scene,
                                                      placement);
            });
            warnings.insert(warnings.end(), placed.warnings.begin(), placed.warnings.end());
            for (const smd::story::PlacedInteraction& p : placed.placed) {
                scene.placed.emplace_back(p.interaction, p.t0);
                watch.stamp("placed '" + p.interaction + "': walks of " + std::to_string(p.delta) +
                            " s, later actions " + std::to_string(p.t_off) + " s later");
            }
            if (!placed.placed.empty()) {
                played_take = &placed.take;
                played_actions = &placed.actions;
            }
        }
        scene.on_track = [&](const std::string& id) { watch.stamp("track '" + id + "' transferred"); };
        const a::Scene out = a::transfer_scene(*played_take, *played_actions, cast.scene_cast(), ground, scene);
        warnings.insert(warnings.end(), out.warnings.begin(), out.warnings.end());
        for (const std::string& w : warnings)
            std::cerr << "smd-transfer: warning: " << w << "\n";
        if (!quiet)
            for (const std::string& n : cast.notes())
                std::cerr << "smd-transfer: " << n << "\n";
        const a::WriteReport report = a::write_glb(out.gltf, output);
        watch.stamp("written");
        const std::size_t characters = out.gltf.characters.size();
        if (!quiet)
            std::cerr << "smd-transfer: wrote " << output << " (" << characters << " character"
                      << (characters == 1 ? "" : "s") << ", " << report.bytes << " bytes)\n";
        return smd::tools::kExitOk;
    });
}
