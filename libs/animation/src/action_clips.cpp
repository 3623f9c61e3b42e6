#include <smd/animation/action_clips.hpp>

#include <smd/animation/attachments.hpp>
#include <smd/animation/retarget.hpp>
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>
#include <smd/io.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

namespace smd::animation {

namespace {

namespace fs = std::filesystem;

std::string canonical_or_same(const fs::path& p) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(p, ec);
    return ec ? p.lexically_normal().string() : c.string();
}

// A clip of the character whose name obviously is the action's: the action's own name, or a
// usual name for it, compared as joint names are (normalized_joint_name: no case, separators or
// prefix, "CharacterArmature|Walk" is "walk").
const RawClip* obvious_clip(const CharacterFile& file, const std::string& action) {
    static const std::map<std::string, std::vector<std::string>> usual{
        {"walk", {"walking", "walkforward"}}, {"idle", {"idleneutral", "idling", "breathingidle"}},
        {"jump", {"jumping"}},                {"punch", {"punchright", "punching", "jab"}},
        {"kick", {"kickright", "kicking"}},   {"greet", {"wave", "waving", "hello"}},
        {"dance", {"dancing"}},               {"run", {"running"}},
        {"walkback", {"walkbackward", "walkingbackward", "runback"}}};
    std::vector<std::string> wanted{normalized_joint_name(action)};
    if (const auto it = usual.find(wanted.front()); it != usual.end())
        wanted.insert(wanted.end(), it->second.begin(), it->second.end());
    for (const std::string& w : wanted)
        for (const RawClip& c : file.clips)
            if (normalized_joint_name(c.name) == w) return &c;
    return nullptr;
}

} // namespace

StrideEstimate estimate_stride(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                               const Transform& placement) {
    StrideEstimate estimate;
    if (clip.frame_count() < 2) {
        estimate.guessed = true;
        return estimate;
    }
    const glm::dmat4 place = to_matrix(placement);
    const std::vector<glm::dvec3> p = world_joint_positions(clip, skeleton);
    const std::size_t joints = skeleton.size();
    auto world = [&](std::size_t f, std::size_t j) { return glm::dvec3(place * glm::dvec4(p[f * joints + j], 1.0)); };
    const glm::dvec3 a = world(0, partition.pelvis), b = world(clip.frame_count() - 1, partition.pelvis);
    const glm::dvec3 d(b.x - a.x, 0.0, b.z - a.z);
    if (glm::length(d) >= 0.05) {
        estimate.stride_m = glm::length(d);
        estimate.travel = d / glm::length(d);
        return estimate;
    }
    // In place: the planted feet slide back by what the walk would cover. A stance foot of a walk in
    // place moves at walking speed, so stance is told by height alone: within 2.5 cm of the lowest
    // the foot gets in the clip.
    // Feet: the legs' third joints, and joints named foot or ankle (some rigs keep the feet as IK
    // targets outside the leg chains, RobotExpressive's Foot.L under its root bone).
    std::vector<std::size_t> feet;
    for (const FootChain& leg : find_legs(skeleton, partition))
        feet.push_back(leg.joints[2]);
    for (std::size_t j = 0; j < joints; ++j) {
        const std::string n = normalized_joint_name(skeleton.joints[j].name);
        if ((n.find("foot") != std::string::npos || n.find("ankle") != std::string::npos) &&
            std::find(feet.begin(), feet.end(), j) == feet.end())
            feet.push_back(j);
    }
    // Each foot counts once (a chain's foot that is also named foot is listed once); a walk cycle's
    // stride is what both feet slide back while planted, one step each.
    double slide = 0.0;
    for (const std::size_t foot : feet) {
        double lowest = world(0, foot).y;
        for (std::size_t f = 1; f < clip.frame_count(); ++f)
            lowest = std::min(lowest, world(f, foot).y);
        std::optional<std::size_t> start;
        for (std::size_t f = 0; f <= clip.frame_count(); ++f) {
            const bool down = f < clip.frame_count() && world(f, foot).y <= lowest + 0.025;
            if (down && !start) start = f;
            if (!down && start) {
                const glm::dvec3 e = world(f - 1, foot) - world(*start, foot);
                slide += std::hypot(e.x, e.z);
                start.reset();
            }
        }
    }
    if (slide >= 0.05) {
        estimate.stride_m = slide;
        estimate.from_feet = true;
        return estimate;
    }
    estimate.stride_m = 1.5 * std::max(0.1, a.y);
    estimate.guessed = true;
    return estimate;
}

ActionClipSet load_action_clips(const Library& library, const std::string& library_path,
                                const ActionClipOptions& options) {
    const fs::path library_dir = fs::path(library_path).parent_path();
    const std::string library_name = fs::path(library_path).filename().string();
    auto clip_path = [&](const ClipRef& ref) {
        const fs::path p(ref.file);
        return canonical_or_same(p.is_absolute() ? p : library_dir / p);
    };
    std::string character_path = options.character_file;
    const ActionSpec* named_by = nullptr; // the library's action whose clip file is the character
    if (character_path.empty())
        for (const ActionSpec& a : library.actions)
            if (a.clip) {
                character_path = clip_path(*a.clip);
                named_by = &a;
                break;
            }
    if (character_path.empty())
        throw Error(Location{library_path, {}, {}, {}}, "no action names a clip, so there is no character to animate");
    if (std::error_code ec; named_by && !fs::exists(character_path, ec))
        throw Error(Location{library_path, {}, {},
                             "action '" + named_by->name + "', clip file '" + named_by->clip->file + "'"},
                    "not found: clip files are relative to the library's folder, and this one resolves to " +
                        character_path + " (fix the path in the library, or give the character with --character FILE)");

    ActionClipSet set;
    set.fps = options.fps;
    set.character = read_character_file(character_path, options.character_name);
    const CharacterFile& file = set.character;
    set.rig.skeleton = file.skeleton;
    set.rig.partition = options.partition_file.empty()
                            ? partition_skeleton(file.skeleton)
                            : partition_skeleton(file.skeleton, read_partition_override(options.partition_file));
    set.rig.placement = file.placement;
    set.rig.partition.attachments = find_attachments(file, set.rig.partition);
    const std::string character_id = canonical_or_same(character_path);

    std::optional<StageFile> beside;
    {
        const fs::path stages_path = fs::path(character_path).replace_extension(".stages.json");
        if (fs::exists(stages_path)) beside = read_stages(stages_path.string());
    }

    if (!(options.scale >= 0.0) || !std::isfinite(options.scale))
        throw Error("character scale must be positive (or 0: automatic), not " + std::to_string(options.scale));
    {
        // The scale rule (ActionClipOptions::scale).
        const double height = rest_height(file.skeleton, to_matrix(file.placement));
        const auto metres = [](double m) {
            std::ostringstream out;
            out.setf(std::ios::fixed);
            out.precision(2);
            out << m << " m";
            return out.str();
        };
        const auto factor = [](double x) {
            std::ostringstream out;
            out.precision(3);
            out << x;
            return out.str();
        };
        const bool plausible = height >= options.min_height && height <= options.max_height;
        set.scale = options.scale;
        if (options.scale == 0.0) {
            set.scale = plausible ? 1.0 : options.human_height / height;
            if (!plausible)
                set.warnings.push_back(display_name(file.file) + ": its skeleton is " + metres(height) +
                                       " tall in its file's units (a person's, about " +
                                       metres(options.human_height) + "): scaled by " + factor(set.scale) +
                                       " (--scale 1 keeps its units, --scale S sets its size)");
        } else if (const double scaled = height * options.scale;
                   scaled < options.min_height || scaled > options.max_height) {
            set.warnings.push_back(display_name(file.file) + ": its skeleton is " + metres(scaled) +
                                   " tall at --scale " + factor(options.scale) +
                                   ", beside a person-sized doodle (--scale auto sizes it to a person's " +
                                   metres(options.human_height) + ")");
        }
    }
    set.rig.placement.scale *= set.scale;
    set.rig.placement.translation *= set.scale;
    std::vector<const ActionSpec*> missing;
    std::map<std::string, std::string> why_missing;
    // The actions the interactions' roles perform (Kiss, Slap, Slapped, §6.5) are played like in-place
    // actions by the character's animation of their name.
    std::vector<ActionSpec> actions = library.actions;
    std::map<std::string, std::string> role_of;
    for (const InteractionSpec& interaction : library.interactions)
        for (const RoleSpec& role : interaction.roles)
            if (!library.find_action(role.action) && role_of.emplace(role.action, interaction.name).second) {
                ActionSpec a;
                a.name = role.action;
                a.pattern = role.pattern;
                a.in_place = true;
                a.clip = ClipRef{character_id, role.action};
                actions.push_back(std::move(a));
            }
    // Retargeting (retarget.hpp): the library's clips authored on another humanoid (the file an
    // entry names) play on this one when it has no clip of its own for the action.
    std::optional<HumanoidMap> target_map;
    std::string target_why;
    bool target_tried = false;
    struct Source {
        CharacterFile file;
        std::optional<Retargeter> retargeter;
        std::optional<StageFile> stages;
        std::string why;
    };
    std::map<std::string, Source> sources; // by canonical path
    const auto source_for = [&](const std::string& path) -> Source& {
        auto it = sources.find(path);
        if (it != sources.end()) return it->second;
        Source& src = sources[path]; // filled in place: the retargeter points into its file
        if (!target_tried) {
            target_tried = true;
            target_map = find_humanoid(file.skeleton, set.rig.partition, &target_why);
        }
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            src.why = "its file " + display_name(path) + " does not exist";
        } else if (!target_map) {
            src.why = display_name(file.file) + " is not a humanoid to retarget onto: " + target_why;
        } else {
            src.file = read_character_file(path);
            const SkeletonPartition partition = partition_skeleton(src.file.skeleton);
            std::string why;
            if (const auto map = find_humanoid(src.file.skeleton, partition, &why)) {
                src.retargeter.emplace(RetargetCharacter{&src.file.skeleton, to_matrix(src.file.placement), *map, {}},
                                       RetargetCharacter{&file.skeleton, to_matrix(file.placement), *target_map,
                                                         set.rig.partition.attachments});
                const fs::path stages_path = fs::path(path).replace_extension(".stages.json");
                if (fs::exists(stages_path, ec)) src.stages = read_stages(stages_path.string());
            } else {
                src.why = display_name(path) + " is not a humanoid: " + why;
            }
        }
        return src;
    };
    // The library's character: where the interactions' roles are retargeted from.
    std::string library_character;
    for (const ActionSpec& a : library.actions)
        if (a.clip) {
            library_character = clip_path(*a.clip);
            break;
        }
    std::vector<std::string> retargeted, matched;
    std::string retargeted_from;
    double planted_moved = 0.0;       // the contacts' IK on retargeted clips: its largest foot move
    std::size_t planted_unreached = 0; // and the frames × legs it could not reach
    for (const ActionSpec& action : actions) {
        // The entry's animation is looked up by name in the character being animated, whether or not
        // it is the file the entry names: a character carrying clips of the library's names plays them.
        // Failing that, a clip of the character's whose name obviously is the action's (Walking for
        // Walk, Wave for Greet); failing that, the entry's clip retargeted from the file it names.
        std::string why;
        const RawClip* raw = nullptr;
        std::optional<Clip> prepared;
        const StageFile* stage_file = beside ? &*beside : nullptr;
        std::string clip_name;
        if (action.clip) {
            const auto it = std::find_if(file.clips.begin(), file.clips.end(),
                                         [&](const RawClip& c) { return c.name == action.clip->animation; });
            if (it != file.clips.end()) raw = &*it;
        }
        if (!raw)
            if (const RawClip* own = obvious_clip(file, action.name)) {
                raw = own;
                matched.push_back(action.name + " '" + own->name + "'");
                set.origin[action.name] = "own";
            }
        if (raw) {
            clip_name = raw->name;
        } else {
            if (!action.clip)
                why = "has no clip";
            else
                why = clip_path(*action.clip) == character_id
                          ? "names animation '" + action.clip->animation + "', which " + display_name(file.file) +
                                " does not have"
                          : "names animation '" + action.clip->animation + "' of " + action.clip->file +
                                ", which the character being animated (" + display_name(file.file) + ") does not have";
            if (role_of.count(action.name))
                why = "(a role of interaction '" + role_of[action.name] + "') has no animation of its name in " +
                      display_name(file.file);
            const std::string from = !action.clip ? std::string()
                                     : role_of.count(action.name) ? library_character
                                                                  : clip_path(*action.clip);
            if (!from.empty() && from != character_id) {
                Source& src = source_for(from);
                const auto it = src.retargeter ? std::find_if(src.file.clips.begin(), src.file.clips.end(),
                                                              [&](const RawClip& c) { return c.name == action.clip->animation; })
                                               : src.file.clips.end();
                if (src.retargeter && it != src.file.clips.end()) {
                    RetargetReport report;
                    prepared = src.retargeter->retarget(build_clip(*it, src.file.skeleton, options.fps), &report);
                    planted_moved = std::max(planted_moved, report.largest_correction);
                    planted_unreached += report.unreached;
                    clip_name = it->name;
                    stage_file = src.stages ? &*src.stages : nullptr;
                    retargeted.push_back(action.name);
                    retargeted_from = display_name(src.file.file);
                    set.origin[action.name] = from;
                    why.clear();
                } else if (!src.why.empty()) {
                    why += " (no retarget: " + src.why + ")";
                }
            }
        }
        if (!why.empty()) {
            why_missing[action.name] = why;
            missing.push_back(&action);
            continue;
        }
        ActionClip c;
        c.action = action.name;
        c.clip_name = clip_name;
        c.cyclic = action.cyclic;
        c.in_place = action.in_place;
        c.jumping = action.jumping;
        c.full_weight_scale = action.full_weight_scale;
        c.clip = prepared ? std::move(*prepared) : build_clip(*raw, file.skeleton, options.fps);
        std::optional<Stages> manual;
        if (stage_file)
            if (const Stages* st = stage_file->find(c.clip_name)) manual = *st;
        StageExtractionParams extraction;
        extraction.travelling_cycle = c.cyclic && !c.in_place;
        c.stages = resolve_stages(c.clip, file.skeleton, manual, extraction);
        if (c.cyclic && !c.in_place) {
            const StrideEstimate st = estimate_stride(c.clip, file.skeleton, set.rig.partition, set.rig.placement);
            c.stride_m = st.stride_m;
            c.travel = st.travel;
            if (st.guessed)
                set.warnings.push_back(display_name(file.file) + ": clip '" + c.clip_name +
                                       "' shows no stride (no root travel, no planted foot): using 1.5 × hip height");
        } else {
            c.travel = glm::dvec3(0.0, 0.0, 1.0);
        }
        set.clips.emplace(action.name, std::move(c));
    }
    if (!matched.empty() || !retargeted.empty()) {
        std::string note = display_name(file.file) + ":";
        if (!matched.empty()) {
            note += " plays its own clips for";
            for (std::size_t k = 0; k < matched.size(); ++k)
                note += (k ? ", " : " ") + matched[k];
        }
        if (!retargeted.empty())
            note += std::string(matched.empty() ? "" : ";") + " plays " + std::to_string(retargeted.size()) +
                    " actions with " + retargeted_from + "'s clips retargeted onto it";
        if (planted_moved > 0.0) {
            const double metres = planted_moved * set.scale; // the file's placement is in the move already
            char buffer[64];
            std::snprintf(buffer, sizeof buffer, "%.1f cm", metres * 100.0);
            note += std::string(", their planted feet held by the legs' IK (moved up to ") + buffer + ")";
            if (planted_unreached > 0)
                note += "; on " + std::to_string(planted_unreached) +
                        " frames × legs a planted foot was out of its leg's reach and stops as near as it goes";
        }
        set.notes.push_back(note);
    }
    if (set.clips.empty())
        throw Error(Location{library_path, {}, {}, {}},
                    "no action has a clip in " + display_name(character_path) + " to play");

    // Fallbacks: the nearest default of the same kind.
    auto first_of = [&](auto&& wanted) -> const ActionClip* {
        for (const ActionSpec& a : library.actions) {
            const auto it = set.clips.find(a.name);
            if (it != set.clips.end() && wanted(it->second)) return &it->second;
        }
        return nullptr;
    };
    auto named = [&](const char* name) -> const ActionClip* {
        const auto it = set.clips.find(name);
        return it == set.clips.end() ? nullptr : &it->second;
    };
    for (const ActionSpec* action : missing) {
        const ActionClip* substitute = nullptr;
        if (action->cyclic && !action->in_place) {
            substitute = named("Walk");
            if (!substitute) substitute = first_of([](const ActionClip& c) { return c.cyclic && !c.in_place; });
        } else if (action->jumping) {
            substitute = named("Jump");
            if (!substitute) substitute = first_of([](const ActionClip& c) { return c.jumping; });
        }
        if (!substitute) substitute = named("Idle");
        if (!substitute) substitute = first_of([](const ActionClip&) { return true; });
        ActionClip c = *substitute;
        c.action = action->name;
        set.fallbacks[action->name] = library_name + ": action '" + action->name + "' " + why_missing[action->name] +
                                      "; it plays '" + substitute->clip_name + "', the default for its kind";
        set.clips.emplace(action->name, std::move(c));
    }
    return set;
}

} // namespace smd::animation
