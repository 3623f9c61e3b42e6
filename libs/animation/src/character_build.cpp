// The project's own characters from their readable sources: rig → skeleton + capsule body,
// keyframe clips → uniformly sampled animations with their metadata in extras. Deterministic, so the
// bundled .glb can be checked against a rebuild byte for byte.

#include <smd/animation/capsule_mesh.hpp>
#include <smd/animation/character_build.hpp>

#include <nlohmann/json.hpp>

namespace smd::animation {

std::string clip_extras_json(const KeyframeClip& clip) {
    nlohmann::ordered_json j;
    j["cyclic"] = clip.cyclic;
    j["in_place"] = clip.in_place;
    j["jumping"] = clip.jumping;
    j["stride_m"] = clip.stride_m;
    j["travel"] = {clip.travel.x, clip.travel.y, clip.travel.z};
    j["stages"] = clip.stages.ends;
    return j.dump();
}

BuiltCharacter build_character(const std::string& name, const RigFile& rig, const std::vector<KeyframeClip>& clips,
                               const CharacterBuildParams& params) {
    BuiltCharacter out;
    CapsuleMeshOptions mesh;
    mesh.segments = params.segments;
    mesh.rings = params.rings;
    mesh.color = params.color;
    mesh.name = name + "_body";
    GltfOutputCharacter character =
        output_character(name, rig.skeleton, {capsule_mesh(rig.skeleton, rig.capsules, mesh)});
    for (const KeyframeClip& clip : clips) {
        character.animations.push_back({build_clip(clip.raw, rig.skeleton, params.rate_hz), clip_extras_json(clip)});
        out.stages.clips.push_back({clip.raw.name, manual_stages(clip)});
    }
    out.gltf.characters.push_back(std::move(character));
    return out;
}

} // namespace smd::animation
