#include <smd/animation/action_clips.hpp>

#include <smd/animation/attachments.hpp>
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>
#include <smd/io.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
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
    if (character_path.empty())
        for (const ActionSpec& a : library.actions)
            if (a.clip) {
                character_path = clip_path(*a.clip);
                break;
            }
    if (character_path.empty())
        throw Error(Location{library_path, {}, {}, {}}, "no action names a clip, so there is no character to animate");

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
    for (const ActionSpec& action : actions) {
        // The entry's animation is looked up by name in the character being animated, whether or not
        // it is the file the entry names: a character carrying clips of the library's names plays them.
        std::string why;
        if (!action.clip)
            why = "has no clip";
        else if (std::none_of(file.clips.begin(), file.clips.end(),
                              [&](const RawClip& c) { return c.name == action.clip->animation; }))
            why = clip_path(*action.clip) == character_id
                      ? "names animation '" + action.clip->animation + "', which " + display_name(file.file) +
                            " does not have"
                      : "names animation '" + action.clip->animation + "' of " + action.clip->file +
                            ", which the character being animated (" + display_name(file.file) + ") does not have";
        if (!why.empty() && role_of.count(action.name))
            why = "(a role of interaction '" + role_of[action.name] + "') has no animation of its name in " +
                  display_name(file.file);
        if (!why.empty()) {
            why_missing[action.name] = why;
            missing.push_back(&action);
            continue;
        }
        ActionClip c;
        c.action = action.name;
        c.clip_name = action.clip->animation;
        c.cyclic = action.cyclic;
        c.in_place = action.in_place;
        c.jumping = action.jumping;
        c.clip = build_clip(find_clip(file, c.clip_name), file.skeleton, options.fps);
        std::optional<Stages> manual;
        if (beside)
            if (const Stages* s = beside->find(c.clip_name)) manual = *s;
        StageExtractionParams extraction;
        extraction.travelling_cycle = c.cyclic && !c.in_place;
        c.stages = resolve_stages(c.clip, file.skeleton, manual, extraction);
        if (c.cyclic && !c.in_place) {
            const StrideEstimate s = estimate_stride(c.clip, file.skeleton, set.rig.partition, set.rig.placement);
            c.stride_m = s.stride_m;
            c.travel = s.travel;
            if (s.guessed)
                set.warnings.push_back(display_name(file.file) + ": clip '" + c.clip_name +
                                       "' shows no stride (no root travel, no planted foot): using 1.5 × hip height");
        } else {
            c.travel = glm::dvec3(0.0, 0.0, 1.0);
        }
        set.clips.emplace(action.name, std::move(c));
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
