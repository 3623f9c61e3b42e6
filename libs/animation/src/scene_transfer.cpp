// transfer_scene: every track of a take played by a character, collected into one glTF scene.
#include <smd/animation/scene_transfer.hpp>

#include "unique_name.hpp"

#include <smd/io.hpp>
#include <smd/validate.hpp>

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace smd::animation {

namespace {

// The track's segments as they will be played: "unknown" ones (the recognizer found nothing) play
// the library's Idle clip, with a warning; any other action must have a clip.
std::vector<ActionSegment> playable_segments(const TrackActions& list, const ActionClipSet& clips,
                                             const std::string& source, std::vector<std::string>& warnings) {
    std::vector<ActionSegment> out;
    for (std::size_t k = 0; k < list.actions.size(); ++k) {
        ActionSegment s = list.actions[k];
        const std::string which = "segment " + std::to_string(k + 1) + " ('" + s.action + "')";
        const Location at{source, {}, {}, "track '" + list.id + "', " + which};
        if (s.match == MatchKind::unknown || s.action == kUnknownAction) {
            if (clips.clips.count("Idle") == 0)
                throw Error(at, "is unrecognized and the library has no Idle to play instead");
            warnings.push_back(list.id + ": " + which + " (" + std::to_string(s.t0) + "–" + std::to_string(s.t1) +
                               " s) was not recognized: playing Idle");
            s.action = "Idle";
        } else if (clips.clips.count(s.action) == 0) {
            std::string known;
            std::size_t n = 0;
            for (const auto& [name, clip] : clips.clips)
                if (n++ < 8) known += (known.empty() ? "" : ", ") + name;
            throw Error(at, "the library has no action '" + s.action + "' (it has " + known +
                                (clips.clips.size() > 8 ? ", ..." : "") + ")");
        }
        out.push_back(std::move(s));
    }
    return out;
}

glm::vec4 color_of(std::size_t k) {
    static const glm::vec4 palette[] = {{0.9f, 0.25f, 0.1f, 1.0f},
                                        {0.1f, 0.45f, 0.9f, 1.0f},
                                        {0.2f, 0.7f, 0.2f, 1.0f},
                                        {0.8f, 0.6f, 0.1f, 1.0f},
                                        {0.6f, 0.2f, 0.8f, 1.0f}};
    return palette[k % 5];
}

void add_debug_curves(const Track& track, const Sequence& sequence, std::size_t index, GltfOutput& gltf) {
    GltfPolyline doodle{track.id + "_doodle", {}, color_of(index)};
    for (const Sample& s : track.samples)
        doodle.points.push_back(s.p);
    GltfPolyline path{track.id + "_path", sequence.root_path, color_of(index) * 0.6f};
    path.color.a = 1.0f;
    if (doodle.points.size() >= 2) gltf.polylines.push_back(std::move(doodle));
    if (path.points.size() >= 2) gltf.polylines.push_back(std::move(path));
}

} // namespace

double rest_bounding_radius(const ActionClipSet& clips) {
    const Skeleton& skeleton = clips.rig.skeleton;
    std::vector<glm::dmat4> world(skeleton.size());
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    std::vector<glm::dvec3> points;
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        const int parent = skeleton.joints[j].parent;
        world[j] = (parent < 0 ? to_matrix(clips.rig.placement) : world[static_cast<std::size_t>(parent)]) *
                   to_matrix(skeleton.joints[j].rest);
        points.emplace_back(world[j][3]);
        lo = glm::min(lo, points.back());
        hi = glm::max(hi, points.back());
    }
    if (points.empty()) return 0.0;
    const glm::dvec3 centre = 0.5 * (lo + hi);
    double r = 0.0;
    for (const glm::dvec3& p : points)
        r = std::max(r, glm::length(p - centre));
    return r;
}

Ground ground_for_take(GroundFile file, const Take& take, const std::string& ground_name,
                       std::vector<std::string>& warnings) {
    for (const std::string& w : file.warnings)
        warnings.push_back(w);
    std::size_t over = 0, total = 0;
    for (const Track& t : take.tracks)
        for (const Sample& s : t.samples) {
            ++total;
            over += file.ground.project(s.p).has_value();
        }
    if (over == 0) {
        warnings.push_back(ground_name + ": the doodle does not overhang this ground anywhere; using the plane y = 0");
        return Ground::plane();
    }
    if (over < total)
        warnings.push_back(ground_name + ": " + std::to_string(total - over) + " of " + std::to_string(total) +
                           " doodle samples are outside the ground; they keep the last height");
    return std::move(file.ground);
}

Scene transfer_scene(const Take& take, const ActionList& actions, const SceneCast& cast, const Ground& ground,
                     const SceneParams& params) {
    validate_actions(actions, take, params.actions_source, params.take_name);
    auto clips_of = [&](const Track& track) -> const ActionClipSet& {
        const auto it = cast.by_track.find(track.id);
        const ActionClipSet* set = it != cast.by_track.end() ? it->second : cast.fallback;
        if (!set) throw Error(params.take_name + ": track '" + track.id + "' has no character to play it");
        return *set;
    };
    // One output rate and one clock: the scene spans every track's samples.
    std::optional<double> fps;
    double scene_start = std::numeric_limits<double>::infinity();
    double scene_end = -std::numeric_limits<double>::infinity();
    for (const Track& track : take.tracks) {
        if (!track.samples.empty()) {
            scene_start = std::min(scene_start, track.samples.front().t);
            scene_end = std::max(scene_end, track.samples.back().t);
        }
        const TrackActions* list = actions.find(track.id);
        if (!list || list->actions.empty()) continue;
        const double rate = clips_of(track).fps;
        if (fps && *fps != rate)
            throw Error(params.take_name + ": the characters' clips were loaded at different rates (" +
                        std::to_string(*fps) + " and " + std::to_string(rate) + " fps)");
        fps = rate;
    }
    SequenceParams sequence_params = params.sequence;
    sequence_params.fps = fps.value_or(30.0); // one output rate: the one the clips were sampled at
    sequence_params.scene_start = scene_start;
    sequence_params.scene_end = scene_end;
    Scene scene;
    GltfOutput& gltf = scene.gltf;
    gltf.always_scene = true;
    std::set<std::string> names, warned;
    std::map<std::string, std::string> character_of; // track id → its character's node name
    std::vector<SegmentRecord> scene_segments; // every character's, each naming its character
    std::size_t index = 0;
    for (const Track& track : take.tracks) {
        const TrackActions* list = actions.find(track.id);
        if (!list || list->actions.empty()) {
            scene.warnings.push_back(params.take_name + ": track '" + track.id +
                                     "' has no actions; it is not animated");
            continue;
        }
        const ActionClipSet& clips = clips_of(track);
        const std::vector<ActionSegment> segments =
            playable_segments(*list, clips, params.actions_source, scene.warnings);
        for (const ActionSegment& s : segments)
            if (const auto it = clips.fallbacks.find(s.action);
                it != clips.fallbacks.end() && warned.insert(it->second).second)
                scene.warnings.push_back(it->second);
        Sequence sequence = within_file(params.take_name, [&] {
            return transfer_sequence(track, segments, clips.clips, clips.rig, ground, sequence_params);
        });
        for (const std::string& w : sequence.warnings)
            scene.warnings.push_back(w);
        GltfOutputCharacter character = output_character(clips.character);
        character.placement = clips.rig.placement; // the sequence's root motion is relative to it
        character.name = unique_name(track.id.empty() ? "character" : track.id, names);
        character_of[track.id] = character.name;
        Clip clip = std::move(sequence.clip); // the largest thing a transfer holds: moved, not copied
        clip.name = character.name;
        for (SegmentRecord s : sequence.segments) {
            s.character = character.name;
            scene_segments.push_back(std::move(s));
        }
        character.animations.push_back({std::move(clip), segments_extras_json(sequence.segments)});
        gltf.characters.push_back(std::move(character));
        if (params.debug_curves) add_debug_curves(track, sequence, index, gltf);
        ++index;
        if (params.on_track) params.on_track(track.id);
    }
    // The terrain the scene was transferred onto, so that viewers show what the feet stand on.
    if (!ground.is_plane()) {
        GltfSurface surface;
        surface.name = "ground";
        for (const Triangle& t : ground.triangles())
            surface.triangle_points.insert(surface.triangle_points.end(), {t.a, t.b, t.c});
        if (!surface.triangle_points.empty()) gltf.surfaces.push_back(std::move(surface));
    }
    if (gltf.characters.empty())
        throw Error(Location{params.actions_source, {}, {}, {}},
                    "no track of " + params.take_name + " has actions to transfer");
    // The interactions the list holds, between characters of the scene, at output times.
    std::vector<InteractionRecord> played;
    for (const InteractionOccurrence& o : actions.interactions) {
        InteractionRecord r;
        r.interaction = o.interaction;
        r.t0 = o.t0 - scene_start;
        r.t1 = o.t1 - scene_start;
        for (const std::string& id : o.tracks)
            if (const auto it = character_of.find(id); it != character_of.end()) r.characters.push_back(it->second);
        if (r.characters.size() == o.tracks.size())
            played.push_back(std::move(r));
        else
            scene.warnings.push_back(params.actions_source + ": interaction '" + o.interaction +
                                     "' names a track that is not animated; it is not recorded");
    }
    gltf.scene_extras_json = segments_extras_json(scene_segments, params.take_name, played);
    return scene;
}

Scene transfer_scene(const Take& take, const ActionList& actions, const ActionClipSet& clips, const Ground& ground,
                     const SceneParams& params) {
    return transfer_scene(take, actions, SceneCast{&clips, {}}, ground, params);
}

} // namespace smd::animation
