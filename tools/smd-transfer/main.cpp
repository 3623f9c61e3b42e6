// smd-transfer: a doodle in, an animated scene out (thesis ch. 5). Each track of the take becomes a
// character playing the sequence of its recognized actions along the doodle's ground-projected path.
#include "tool_support.hpp"

#include <smd/animation/action_clips.hpp>
#include <smd/animation/ground.hpp>
#include <smd/animation/sequence_transfer.hpp>
#include <smd/io.hpp>
#include <smd/laban/model.hpp>
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/recognize.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

namespace {

namespace a = smd::animation;

// Every segment of the list must fit the take: known tracks, sample ranges inside the track, times
// that agree with the samples, known actions. "unknown" segments (the recognizer found nothing) play
// the library's Idle clip, with a warning.
std::vector<smd::ActionSegment> checked_segments(const smd::TrackActions& list, const smd::Track& track,
                                                 const a::ActionClipSet& clips, const std::string& actions_file,
                                                 std::vector<std::string>& warnings) {
    std::vector<smd::ActionSegment> out;
    const smd::Location at{actions_file, {}, {}, "track '" + list.id + "'"};
    for (std::size_t k = 0; k < list.actions.size(); ++k) {
        smd::ActionSegment s = list.actions[k];
        const std::string which = "segment " + std::to_string(k) + " ('" + s.action + "')";
        if (s.first > s.last || s.last >= track.size())
            throw smd::Error(at, which + " covers samples " + std::to_string(s.first) + "–" + std::to_string(s.last) +
                                     " but the track has " + std::to_string(track.size()));
        if (!out.empty() && s.first < out.back().last)
            throw smd::Error(at, which + " starts at sample " + std::to_string(s.first) +
                                     ", before the previous segment ends at " + std::to_string(out.back().last));
        if (s.match == smd::MatchKind::Unknown || s.action == smd::recognition::kUnknownAction) {
            if (clips.clips.count("Idle") == 0)
                throw smd::Error(at, which + " is unrecognized and the library has no Idle to play instead");
            warnings.push_back(list.id + ": " + which + " (" + std::to_string(s.t0) + "–" + std::to_string(s.t1) +
                               " s) was not recognized: playing Idle");
            s.action = "Idle";
        } else if (clips.clips.count(s.action) == 0) {
            std::string known;
            std::size_t n = 0;
            for (const auto& [name, clip] : clips.clips)
                if (n++ < 8) known += (known.empty() ? "" : ", ") + name;
            throw smd::Error(at, which + ": the library has no action '" + s.action + "' (it has " + known +
                                     (clips.clips.size() > 8 ? ", ..." : "") + ")");
        }
        out.push_back(std::move(s));
    }
    return out;
}

std::string unique_name(std::string name, std::set<std::string>& taken) {
    if (name.empty()) name = "character";
    std::string candidate = name;
    for (int k = 2; !taken.insert(candidate).second; ++k)
        candidate = name + "_" + std::to_string(k);
    return candidate;
}

glm::vec4 color_of(std::size_t k) {
    static const glm::vec4 palette[] = {{0.9f, 0.25f, 0.1f, 1.0f}, {0.1f, 0.45f, 0.9f, 1.0f}, {0.2f, 0.7f, 0.2f, 1.0f},
                                        {0.8f, 0.6f, 0.1f, 1.0f},  {0.6f, 0.2f, 0.8f, 1.0f}};
    return palette[k % 5];
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Transfer a doodle to an animated scene (.glb): each track's actions are played by a\n"
                 "character along the doodle's ground-projected path (thesis ch. 5). Recognizes the take\n"
                 "first when no action list is given. Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-transfer"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string take_path, actions_path, library_path, ground_path, output, facing = "path", apex = "alpha";
    std::string laban_path = "default";
    std::string character_path, character_name, partition_path;
    bool debug_curves = false, neutral = false, quiet = false;
    double clip_scale = 1.0;
    a::SequenceParams params;
    app.add_option("TAKE", take_path, "take or stream (smd-take/1, smd-stream/1); - reads standard input")
        ->required();
    app.add_option("-a,--actions", actions_path, "action list (smd-actions/1); default: recognize the take");
    app.add_option("-l,--library", library_path, "action library (default: the bundled default library)");
    app.add_option("-g,--ground", ground_path, "ground mesh (.glb/.gltf; default: the plane y = 0)");
    app.add_option("--fps", params.fps, "output frame rate")->capture_default_str()->check(CLI::Range(1.0, 240.0));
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
    app.add_flag("--enforce-positioning", params.enforce_positioning,
                 "in-place actions end with a walk to where the doodle went (5.2), instead of shifting the rest back");
    app.add_flag("--neutral", neutral, "ignore the efforts (no Laban stylization)");
    app.add_option("--laban", laban_path,
                   "without --actions: the Laban model that reads each recognized segment's Effort (smd-laban/1); "
                   "'default' is the bundled data/laban/default.laban.json, 'none' leaves the segments neutral")
        ->capture_default_str();
    app.add_option("--character", character_path, "character file to animate (default: the library's clips' file)");
    app.add_option("--character-name", character_name, "glTF character within it (default: the first)");
    app.add_option("--partition", partition_path, "spine override (smd-partition/1)");
    app.add_option("--scale", clip_scale, "the character's size in the scene (its file's units times this)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_flag("--debug-curves", debug_curves, "also write the doodle and the transferred path as line strips");
    app.add_flag("-q,--quiet", quiet, "no progress or timing on stderr");
    app.add_option("-o,--output", output, ".glb to write")->required();

    return smd::tools::run(app, argc, argv, [&] {
        using clock = std::chrono::steady_clock;
        const auto started = clock::now();
        const bool chatty = !quiet && isatty(STDERR_FILENO);
        auto stamp = [&](const char* what) {
            if (chatty)
                std::cerr << "smd-transfer: " << what << " ("
                          << std::chrono::duration<double, std::milli>(clock::now() - started).count() << " ms)\n";
        };
        params.trajectory.facing = facing == "prop" ? a::Facing::prop : a::Facing::path;
        params.trajectory.apex = apex == "doodle" ? a::JumpApex::doodle : a::JumpApex::alpha;
        params.stylize = !neutral;
        params.stylize_params.rate_hz = params.fps;

        const smd::Take take = smd::read_any_take(take_path);
        if (library_path.empty()) library_path = smd::tools::bundled_data("actions/default.library.json");
        const smd::Library library = smd::read_library(library_path);
        smd::ActionList actions;
        std::string actions_file = actions_path;
        if (actions_path.empty()) {
            actions = smd::recognition::recognize(take, library);
            actions_file = "(recognized from " + smd::display_name(take_path) + ")";
            stamp("recognized");
            if (laban_path != "none" && !neutral) {
                const smd::laban::LabanModel model = smd::laban::read_laban_model(
                    laban_path == "default" ? smd::tools::bundled_data("laban/default.laban.json") : laban_path);
                smd::tools::within_file(smd::display_name(take_path),
                                        [&] { return smd::laban::classify_actions(model, take, actions); });
                stamp("classified efforts");
            }
        } else {
            actions = smd::read_actions(actions_path);
        }
        a::ActionClipOptions clip_options;
        clip_options.fps = params.fps;
        clip_options.character_file = character_path;
        clip_options.character_name = character_name;
        clip_options.partition_file = partition_path;
        clip_options.scale = clip_scale;
        const a::ActionClipSet clips =
            smd::tools::within_file(library_path, [&] { return a::load_action_clips(library, library_path, clip_options); });
        std::vector<std::string> warnings = clips.warnings;
        stamp("clips loaded");

        a::Ground ground;
        if (!ground_path.empty()) {
            a::GroundFile g = a::read_ground(ground_path);
            for (const std::string& w : g.warnings)
                warnings.push_back(w);
            // A ground the doodle does not overhang at all is no ground for it: the plane instead.
            std::size_t over = 0, total = 0;
            for (const smd::Track& t : take.tracks)
                for (const smd::Sample& s : t.samples) {
                    ++total;
                    over += g.ground.project(s.p).has_value();
                }
            if (over == 0) {
                warnings.push_back(smd::display_name(ground_path) +
                                   ": the doodle does not overhang this ground anywhere; using the plane y = 0");
            } else {
                if (over < total)
                    warnings.push_back(smd::display_name(ground_path) + ": " + std::to_string(total - over) + " of " +
                                       std::to_string(total) +
                                       " doodle samples are outside the ground; they keep the last height");
                ground = std::move(g.ground);
            }
        }

        // Every track of the list must exist in the take.
        for (const smd::TrackActions& list : actions.tracks)
            if (!take.find(list.id))
                throw smd::Error(smd::Location{actions_file, {}, {}, "track '" + list.id + "'"},
                                 "names a track that " + smd::display_name(take_path) + " does not have");

        a::GltfOutput gltf;
        gltf.always_scene = true;
        std::set<std::string> names, warned;
        // The scene's extras: every character's segments, each naming its character.
        nlohmann::ordered_json scene_extras;
        scene_extras["take"] = smd::display_name(take_path);
        scene_extras["segments"] = nlohmann::ordered_json::array();
        std::size_t index = 0;
        for (const smd::Track& track : take.tracks) {
            const smd::TrackActions* list = actions.find(track.id);
            if (!list || list->actions.empty()) {
                warnings.push_back(smd::display_name(take_path) + ": track '" + track.id +
                                   "' has no actions; it is not animated");
                continue;
            }
            const std::vector<smd::ActionSegment> segments = checked_segments(*list, track, clips, actions_file, warnings);
            for (const smd::ActionSegment& s : segments)
                if (const auto it = clips.fallbacks.find(s.action); it != clips.fallbacks.end() && warned.insert(s.action).second)
                    warnings.push_back(it->second);
            a::Sequence sequence = smd::tools::within_file(smd::display_name(take_path), [&] {
                return a::transfer_sequence(track, segments, clips.clips, clips.rig, ground, params);
            });
            for (const std::string& w : sequence.warnings)
                warnings.push_back(w);
            a::GltfOutputCharacter character = a::output_character(clips.character);
            character.placement = clips.rig.placement; // the sequence's root motion is relative to it
            character.name = unique_name(track.character.empty() ? track.id : track.character, names);
            a::Clip clip = std::move(sequence.clip); // the largest thing a transfer holds: moved, not copied
            clip.name = character.name;
            const std::string extras = a::sequence_extras_json(sequence);
            const nlohmann::ordered_json parsed = nlohmann::ordered_json::parse(extras);
            for (nlohmann::ordered_json segment : parsed.at("segments")) {
                segment["character"] = character.name;
                scene_extras["segments"].push_back(std::move(segment));
            }
            character.animations.push_back({std::move(clip), extras});
            gltf.characters.push_back(std::move(character));
            if (debug_curves) {
                a::GltfPolyline doodle{track.id + "_doodle", {}, color_of(index)};
                for (const smd::Sample& s : track.samples)
                    doodle.points.push_back(s.p);
                a::GltfPolyline path{track.id + "_path", sequence.root_path, color_of(index) * 0.6f};
                path.color.a = 1.0f;
                if (doodle.points.size() >= 2) gltf.polylines.push_back(std::move(doodle));
                if (path.points.size() >= 2) gltf.polylines.push_back(std::move(path));
            }
            ++index;
            stamp(("track '" + track.id + "' transferred").c_str());
        }
        // The terrain the scene was transferred onto, so that viewers show what the feet stand on.
        if (!ground.is_plane()) {
            a::GltfSurface surface;
            surface.name = "ground";
            for (const a::Triangle& t : ground.triangles())
                surface.triangle_points.insert(surface.triangle_points.end(), {t.a, t.b, t.c});
            if (!surface.triangle_points.empty()) gltf.surfaces.push_back(std::move(surface));
        }
        if (gltf.characters.empty())
            throw smd::Error(smd::Location{actions_file, {}, {}, {}},
                             "no track of " + smd::display_name(take_path) + " has actions to transfer");
        for (const std::string& w : warnings)
            std::cerr << "smd-transfer: warning: " << w << "\n";
        gltf.scene_extras_json = scene_extras.dump();
        const a::WriteReport report = a::write_glb(gltf, output);
        stamp("written");
        if (!quiet)
            std::cerr << "smd-transfer: wrote " << output << " (" << gltf.characters.size() << " character"
                      << (gltf.characters.size() == 1 ? "" : "s") << ", " << report.bytes << " bytes)\n";
        return smd::tools::kExitOk;
    });
}
