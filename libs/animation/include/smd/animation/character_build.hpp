#pragma once
// Building a character's .glb from its readable sources (data/characters/README.md): the rig's
// skeleton with a capsule body skinned to it, and every keyframe clip sampled as an animation whose
// extras say what the transfer needs (cyclic, in place, jumping, stride, travel, stages), plus the
// stages file of the clips (smd-stages/1, docs/formats.md#stages--smd-stages1-stagesjson).

#include <smd/animation/gltf.hpp>
#include <smd/animation/rig.hpp>
#include <smd/animation/stages.hpp>

#include <string>
#include <vector>

namespace smd::animation {

struct BuiltCharacter {
    GltfOutput gltf;  // one character, one animation per clip (in clip order)
    StageFile stages; // the clips' hand-given stages
};

struct CharacterBuildParams {
    double rate_hz = 30.0;
    glm::vec4 color{0.78f, 0.80f, 0.84f, 1.0f}; // the body's colour when the rig gives none
    int segments = 16;
    int rings = 6;
};

// The animation extras: {"cyclic","in_place","jumping","stride_m","travel":[x,y,z],"stages":[5 ends]}.
std::string clip_extras_json(const KeyframeClip& clip);

// The body is one skinned capsule mesh per colour (`<name>_body`, then `<name>_body_2`, … in the
// order the capsules first use them): a rig without colours is one mesh of `params.color`.
BuiltCharacter build_character(const std::string& name, const RigFile& rig, const std::vector<KeyframeClip>& clips,
                               const CharacterBuildParams& params = {});

// A character folder's sources (data/characters/<name>/): `rig.json`, and the clips of the folder it
// names (`clips/` by default), their root motion scaled as it says; `name` is the folder's name.
struct CharacterSources {
    std::string name;
    RigFile rig;
    std::vector<KeyframeClip> clips;
};
CharacterSources read_character_sources(const std::string& folder);

} // namespace smd::animation
