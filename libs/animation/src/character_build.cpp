// The project's own characters from their readable sources: rig → skeleton + capsule body,
// keyframe clips → uniformly sampled animations with their metadata in extras. Deterministic, so the
// bundled .glb can be checked against a rebuild byte for byte.

#include <smd/animation/capsule_mesh.hpp>
#include <smd/animation/character_build.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <utility>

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
    // The capsules grouped by colour, in the order the colours first appear.
    const glm::vec4 body = rig.color.value_or(params.color);
    std::vector<std::pair<glm::vec4, std::vector<Capsule>>> groups;
    for (std::size_t i = 0; i < rig.capsules.size(); ++i) {
        const glm::vec4 color = i < rig.capsule_colors.size() && rig.capsule_colors[i] ? *rig.capsule_colors[i] : body;
        auto group = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == color; });
        if (group == groups.end()) group = groups.insert(groups.end(), {color, {}});
        group->second.push_back(rig.capsules[i]);
    }
    if (groups.empty()) groups.push_back({body, {}});
    std::vector<SkinnedMesh> meshes;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        CapsuleMeshOptions mesh;
        mesh.segments = params.segments;
        mesh.rings = params.rings;
        mesh.color = groups[g].first;
        mesh.name = name + "_body" + (g == 0 ? std::string() : "_" + std::to_string(g + 1));
        meshes.push_back(capsule_mesh(rig.skeleton, groups[g].second, mesh));
    }
    GltfOutputCharacter character = output_character(name, rig.skeleton, std::move(meshes));
    for (const KeyframeClip& clip : clips) {
        character.animations.push_back({build_clip(clip.raw, rig.skeleton, params.rate_hz), clip_extras_json(clip)});
        out.stages.clips.push_back({clip.raw.name, manual_stages(clip)});
    }
    out.gltf.characters.push_back(std::move(character));
    return out;
}

CharacterSources read_character_sources(const std::string& folder) {
    namespace fs = std::filesystem;
    const fs::path dir(folder);
    CharacterSources sources;
    fs::path absolute = fs::absolute(dir).lexically_normal();
    if (absolute.filename().empty()) absolute = absolute.parent_path(); // "mannequin/"
    sources.name = absolute.filename().string();
    if (sources.name.empty()) sources.name = "character";
    sources.rig = read_rig((dir / "rig.json").string());
    sources.clips =
        read_keyframe_clips((dir / sources.rig.clips_folder).lexically_normal().string(), sources.rig.skeleton);
    if (sources.rig.clip_root_scale != 1.0)
        for (KeyframeClip& clip : sources.clips)
            scale_root_motion(clip, sources.rig.clip_root_scale);
    return sources;
}

} // namespace smd::animation
