// transfer_scene: every track of a take played by a character, collected into one glTF scene.
#include <smd/animation/scene_transfer.hpp>

#include "unique_name.hpp"

#include <smd/animation/attachments.hpp>
#include <smd/animation/pose.hpp>
#include <smd/io.hpp>
#include <smd/suggest.hpp>
#include <smd/validate.hpp>

#include <algorithm>
#include <array>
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
            std::vector<std::string> known;
            known.reserve(clips.clips.size());
            for (const auto& [name, clip] : clips.clips)
                known.push_back(name);
            const std::string hint = did_you_mean(s.action, known);
            throw Error(at, "the library has no action '" + s.action + "'" + (hint.empty() ? "" : " (" + hint + ")") +
                                " (it has " + quoted_list(known, 8) + ")");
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

// What the interactions need of a track as it was played: its segments (take seconds) and, per
// piece, which segment it plays and how source seconds map to take seconds.
struct PieceTiming {
    std::size_t segment = 0;
    double s0 = 0.0, s1 = 0.0, o0 = 0.0, o1 = 0.0;
    Stages stages;
};

struct PlayedTrack {
    std::size_t character = 0; // index into the scene's characters
    const std::vector<Attachment>* attachments = nullptr; // its rig's helpers
    std::vector<ActionSegment> actions;
    std::vector<PieceTiming> pieces;
};

constexpr std::array<std::string_view, action_stage_count> kStageNames{"preparation", "anticipation", "execution",
                                                                       "follow_through", "transition"};


// The take seconds segment k is played over, and the take time of `stage` at `phase` in its clip.
struct SegmentTiming {
    double t0 = 0.0, t1 = 0.0, contact = 0.0;
    double stage0 = 0.0, stage1 = 0.0; // the stage's take seconds
};
std::optional<SegmentTiming> segment_timing(const PlayedTrack& track, std::size_t segment, std::string_view stage,
                                            double phase) {
    std::optional<SegmentTiming> out;
    const std::size_t k = std::size_t(std::find(kStageNames.begin(), kStageNames.end(), stage) - kStageNames.begin());
    for (const PieceTiming& p : track.pieces) {
        if (p.segment != segment) continue;
        if (!out) {
            out = SegmentTiming{p.o0, p.o1, p.o0};
            const double start = k == 0 ? 0.0 : p.stages.ends[std::min(k, action_stage_count) - 1];
            const double end = p.stages.ends[std::min(k, action_stage_count - 1)];
            auto take_time = [&](double source) {
                const double c = std::clamp(source, p.s0, p.s1);
                return p.s1 > p.s0 ? p.o0 + (c - p.s0) * (p.o1 - p.o0) / (p.s1 - p.s0) : p.o0;
            };
            out->contact = take_time(start + phase * (end - start));
            out->stage0 = take_time(start);
            out->stage1 = take_time(end);
        }
        out->t0 = std::min(out->t0, p.o0);
        out->t1 = std::max(out->t1, p.o1);
    }
    return out;
}

std::optional<std::size_t> find_joint(const Skeleton& skeleton, const std::vector<std::string>& names) {
    for (const std::string& name : names)
        for (std::size_t j = 0; j < skeleton.size(); ++j)
            if (skeleton.joints[j].name == name) return j;
    return std::nullopt;
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names)
        out += (out.empty() ? "'" : ", '") + n + "'";
    return out;
}

// The time within `stage` (output seconds) at which the request's two joints are closest as the
// clips play them, the nominal time winning ties: the contact is made where the clips come nearest
// to making it, so the adaptation moves them least (§6.2.2 gives no time).
double closest_time(std::span<const ContactActor> actors, const ContactRequest& r, double nominal,
                    std::pair<double, double> stage) {
    const ContactActor& a = actors[r.a.actor];
    const ContactActor& b = actors[r.b.actor];
    const double rate = a.clip->rate_hz;
    if (a.clip->frame_count() < 3 || b.clip->frame_count() != a.clip->frame_count()) return nominal;
    const long long last = static_cast<long long>(a.clip->frame_count()) - 2;
    const long long f0 = std::clamp(std::llround(stage.first * rate), 1LL, last);
    const long long f1 = std::clamp(std::llround(stage.second * rate), f0, last);
    std::vector<glm::dmat4> wa(a.skeleton->size()), wb(b.skeleton->size());
    double best_t = nominal, best = std::numeric_limits<double>::infinity();
    for (long long f = f0; f <= f1; ++f) {
        forward_kinematics(*a.skeleton, a.clip->frame(std::size_t(f)), wa, a.placement);
        forward_kinematics(*b.skeleton, b.clip->frame(std::size_t(f)), wb, b.placement);
        const double d = glm::length(glm::dvec3(wa[r.a.joint][3]) - glm::dvec3(wb[r.b.joint][3]));
        const double t = double(f) / rate;
        if (d < best - 1e-6 || (std::abs(d - best) <= 1e-6 && std::abs(t - nominal) < std::abs(best_t - nominal))) {
            best = d;
            best_t = t;
        }
    }
    return best_t;
}

// Holds the occurrence's contacts (§6.2.2 method 2) on the scene's clips; the record gets them.
void play_contacts(const InteractionOccurrence& o, const InteractionSpec& spec,
                   const std::map<std::string, PlayedTrack>& played, GltfOutput& gltf, double scene_start,
                   const SceneParams& params, InteractionRecord& record, std::vector<std::string>& warnings) {
    const std::string what = params.actions_source + ": interaction '" + o.interaction + "' at " +
                             std::to_string(o.t0) + " s";
    std::vector<ContactActor> actors;
    for (GltfOutputCharacter& c : gltf.characters)
        actors.push_back({&c.skeleton, to_matrix(c.placement), &c.animations.front().clip});
    const std::vector<std::vector<std::string>> names = written_joint_names(gltf);
    for (std::size_t n = 0; n < spec.contacts.size(); ++n) {
        const ContactSpec& c = spec.contacts[n];
        const std::string which = what + ", contact " + std::to_string(n + 1);
        ContactRequest request;
        std::optional<double> time;
        std::pair<double, double> stage;
        bool ok = true;
        for (const auto* end : {&c.a, &c.b}) {
            const std::size_t role = std::size_t(end->role);
            if (role >= o.tracks.size() || role >= spec.roles.size()) {
                ok = false;
                break;
            }
            const PlayedTrack& track = played.at(o.tracks[role]);
            const Skeleton& skeleton = gltf.characters[track.character].skeleton;
            const std::optional<std::size_t> joint = find_joint(skeleton, end->joints);
            const std::optional<std::size_t> segment = role_segment(track.actions, spec.roles[role].action, o.t0, o.t1);
            const std::optional<SegmentTiming> timing =
                segment ? segment_timing(track, *segment, c.stage, c.phase) : std::nullopt;
            if (!joint || !timing) {
                warnings.push_back(which + ": " +
                                   (!joint ? "character '" + gltf.characters[track.character].name +
                                                 "' has no joint " + joined(end->joints)
                                           : "track '" + o.tracks[role] + "' plays no '" + spec.roles[role].action +
                                                 "' there") +
                                   "; the contact is not held");
                ok = false;
                break;
            }
            ContactEnd& e = end == &c.a ? request.a : request.b;
            e.actor = track.character;
            e.joint = *joint;
            e.window0 = timing->t0 - scene_start;
            e.window1 = timing->t1 - scene_start;
            if (end == &c.a) {
                time = timing->contact - scene_start;
                stage = {timing->stage0 - scene_start, timing->stage1 - scene_start};
            }
        }
        if (!ok || !time) continue;
        request.t = closest_time(actors, request, *time, stage);
        request.lambda = c.target == ContactSpec::Target::a ? 0.0 : c.target == ContactSpec::Target::b ? 1.0 : 0.5;
        const ContactOutcome outcome = apply_contact(actors, request, params.contact);
        if (!outcome.reachable || outcome.distance_after > 0.01)
            warnings.push_back(which + ": the characters cannot reach each other (" +
                               std::to_string(outcome.distance_after) + " m apart at " + std::to_string(outcome.t) +
                               " s); stand them closer");
        record.contacts.push_back(
            {outcome.t, names[request.a.actor][request.a.joint], names[request.b.actor][request.b.joint]});
    }
    if (!record.contacts.empty()) record.method = "contacts";
}

} // namespace

std::optional<std::size_t> role_segment(std::span<const ActionSegment> segments, const std::string& action, double t0,
                                        double t1) {
    std::optional<std::size_t> best;
    double most = -1.0;
    for (std::size_t k = 0; k < segments.size(); ++k) {
        if (segments[k].action != action) continue;
        const double overlap = std::min(t1, segments[k].t1) - std::max(t0, segments[k].t0);
        if (overlap > most) {
            most = overlap;
            best = k;
        }
    }
    return best;
}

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
    std::map<std::string, PlayedTrack> played_tracks;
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
        PlayedTrack timing;
        timing.character = gltf.characters.size();
        timing.attachments = &clips.rig.partition.attachments;
        Sequence sequence = within_file(params.take_name, [&] {
            SequencePlan plan = plan_sequence(track, segments, clips.clips, clips.rig, ground, sequence_params);
            timing.actions = plan.actions;
            for (const SequencePiece& p : plan.pieces)
                timing.pieces.push_back({p.segment, p.s0, p.s1, p.o0, p.o1, p.stages});
            return render_sequence(std::move(plan), track, clips.rig, sequence_params);
        });
        played_tracks[track.id] = std::move(timing);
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
        if (r.characters.size() == o.tracks.size()) {
            const auto spec = std::find_if(params.interactions.begin(), params.interactions.end(),
                                           [&](const InteractionSpec& i) { return i.name == o.interaction; });
            if (params.interaction_method == InteractionMethod::contacts && spec != params.interactions.end())
                play_contacts(o, *spec, played_tracks, gltf, scene_start, params, r, scene.warnings);
            for (const auto& [name, t0] : params.placed)
                if (name == o.interaction && std::abs(t0 - o.t0) < 1e-9) r.method = "placement";
            played.push_back(std::move(r));
        } else
            scene.warnings.push_back(params.actions_source + ": interaction '" + o.interaction +
                                     "' names a track that is not animated; it is not recorded");
    }
    // The contacts' IK bent the characters' chains: their helpers follow (attachments.hpp).
    for (const auto& [id, t] : played_tracks)
        if (t.attachments && !t.attachments->empty())
            keep_attached(gltf.characters[t.character].skeleton, *t.attachments,
                          gltf.characters[t.character].animations.front().clip);
    gltf.scene_extras_json = segments_extras_json(scene_segments, params.take_name, played);
    return scene;
}

Scene transfer_scene(const Take& take, const ActionList& actions, const ActionClipSet& clips, const Ground& ground,
                     const SceneParams& params) {
    return transfer_scene(take, actions, SceneCast{&clips, {}}, ground, params);
}

} // namespace smd::animation
