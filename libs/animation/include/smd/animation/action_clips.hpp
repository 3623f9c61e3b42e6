#pragma once
// The clips a library's actions are played with, for one character: what smd-transfer hands to the
// sequence transfer (one set per character of a scene). Each action's clip is the animation its
// library entry names, looked up by name in the character being animated: the file the entry names
// (relative to the library's folder) when that is the character, and otherwise the character's own
// file all the same, so a character carrying clips of the same names (the bundled puppet, built from
// the mannequin's clips) plays the library the mannequin's file is named in. Its stages come from the
// `.stages.json` beside the character's file when it has the clip, else are extracted (§5.3.2); its
// stride and travel direction are measured from the clip.
//
// A character without an animation of the entry's name plays, in this order: its own clip whose
// name obviously is the action's (Walking or Walk for Walk, Wave for Greet, "CharacterArmature|Idle"
// for Idle); the entry's clip retargeted from the file the entry names (retarget.hpp) when both are
// humanoids — so any humanoid plays the default library; else a default clip of the action's kind,
// with a warning; which one: docs/decisions.md#53-animation-sequence-transfer. What was matched and
// retargeted is listed in `notes`.

#include <smd/animation/character_file.hpp>
#include <smd/animation/sequence_transfer.hpp>
#include <smd/library.hpp>

#include <map>
#include <string>
#include <vector>

namespace smd::animation {

struct ActionClipSet {
    CharacterFile character;
    SequenceCharacter rig; // skeleton, partition, placement
    // By action name: every action of the library, and every action its interactions' roles perform
    // (played by the character's animation of that name, else the default for in-place actions).
    std::map<std::string, ActionClip> clips;
    // Actions that play another action's clip: why, and which ("action 'Stomp' has no clip; plays
    // 'Idle'"). Callers warn about the ones they use.
    std::map<std::string, std::string> fallbacks;
    std::vector<std::string> warnings; // about clips that are used as they are (e.g. a guessed stride)
    // What was chosen without being named: the character's own clips matched to actions by name
    // (Walking for Walk), the actions played by clips retargeted from the library's character.
    std::vector<std::string> notes;
    // By action, where its clip came from when the library entry's animation is not the
    // character's: "own" (its clip named like the action) or the file it was retargeted from.
    std::map<std::string, std::string> origin;
    double fps = 30.0; // the output rate the clips were sampled at (ActionClipOptions::fps)
    double scale = 1.0; // the scale applied (ActionClipOptions::scale, or the automatic one)
};

struct ActionClipOptions {
    double fps = 30.0; // the output rate: every clip is sampled at it, and a scene plays at it
    // The character file to animate; empty: the file of the first action that names one.
    std::string character_file;
    std::string character_name; // glTF character within it ("" = the first)
    std::string partition_file; // smd-partition/1 override ("" = found by name)
    // The character's size in the scene (multiplies its placement); 0: automatic. Automatic keeps a
    // character whose rest height (its joints' vertical extent in its file's units, taken as metres)
    // is within [min_height, max_height] m and sizes any other to human_height, with a warning (the
    // mannequin's joints span 1.72 m; RobotExpressive's 2.98 units, its mesh 4.5). A given scale is applied as is, with a warning when it
    // makes the character implausibly small or large.
    double scale = 1.0;
    double min_height = 0.3, max_height = 2.2, human_height = 1.7;
};

// Throws smd::Error naming the library (and action) when no action has a clip to fall back on, or
// the character file cannot be read.
ActionClipSet load_action_clips(const Library& library, const std::string& library_path,
                                const ActionClipOptions& options = {});

// A cyclic clip's stride and travel direction: the root's horizontal displacement over the clip
// when it travels (≥ 5 cm); for a clip walking in place, the distance its planted feet slide back
// over one cycle (the ground the walk would cover), travel +Z; failing that, 1.5 × the hip height.
struct StrideEstimate {
    double stride_m = 0.0;
    glm::dvec3 travel{0.0, 0.0, 1.0};
    bool from_feet = false;
    bool guessed = false;
};
StrideEstimate estimate_stride(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                               const Transform& placement);

} // namespace smd::animation
