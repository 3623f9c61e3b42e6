// Reading animated characters from glTF or BVH behind one interface, and the joint-trajectory
// extraction of smd-extract (a joint's global motion as a take, cf. thesis Fig. 5.16).

#include <smd/animation/bvh.hpp>
#include <smd/animation/capsule_mesh.hpp>
#include <smd/animation/character_file.hpp>
#include <smd/animation/pose.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/suggest.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace smd::animation {

namespace {

bool is_bvh(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".bvh";
}

} // namespace

CharacterFile read_character_file(const std::string& path, const std::string& character) {
    CharacterFile out;
    out.file = display_name(path);
    if (is_bvh(path)) {
        if (!character.empty())
            throw Error(Location{out.file, {}, {}, {}}, "a BVH file has one character; --character does not apply");
        BvhDocument doc = read_bvh(path);
        out.name = std::filesystem::path(path).stem().string();
        out.skeleton = std::move(doc.skeleton);
        compute_inverse_bind_matrices(out.skeleton);
        doc.clip.name = doc.clip.name.empty() ? out.name : doc.clip.name;
        out.clips.push_back(std::move(doc.clip));
        out.native_rate_hz = 1.0 / doc.frame_time;
        out.warnings = std::move(doc.warnings);
        const auto capsules = bone_capsules(out.skeleton);
        out.body.push_back(capsule_mesh(out.skeleton, capsules));
        return out;
    }
    GltfFile gltf = read_gltf(path);
    out.warnings = std::move(gltf.warnings);
    if (gltf.characters.empty()) throw Error(Location{out.file, {}, {}, {}}, "has no skinned character");
    auto chosen = gltf.characters.begin();
    if (!character.empty()) {
        chosen = std::find_if(gltf.characters.begin(), gltf.characters.end(),
                              [&](const GltfCharacter& c) { return c.name == character; });
        if (chosen == gltf.characters.end()) {
            std::string names;
            for (const GltfCharacter& c : gltf.characters)
                names += (names.empty() ? "'" : ", '") + c.name + "'";
            throw Error(Location{out.file, {}, {}, {}}, "has no character '" + character + "' (it has " + names + ")");
        }
    }
    out.name = chosen->name;
    out.skeleton = std::move(chosen->skeleton);
    out.clips = std::move(chosen->clips);
    out.placement = chosen->placement;
    out.document = std::move(chosen->document);
    out.document_character = chosen->document_character;
    return out;
}

const RawClip& find_clip(const CharacterFile& file, const std::string& name) {
    for (const RawClip& clip : file.clips)
        if (clip.name == name) return clip;
    std::vector<std::string> names;
    names.reserve(file.clips.size());
    for (const RawClip& clip : file.clips)
        names.push_back(clip.name);
    // Near misses of the whole name, else of the name after an armature prefix ("Walk" for
    // "CharacterArmature|Walk").
    std::string hint = did_you_mean(name, names);
    if (hint.empty()) {
        std::vector<std::string> near;
        for (const std::string& n : names) {
            const std::size_t bar = n.find('|');
            const std::string tail = bar == std::string::npos ? n : n.substr(bar + 1);
            if (edit_distance(tail, name) <= std::max<std::size_t>(1, name.size() / 3) && near.size() < 3)
                near.push_back(n);
        }
        for (std::size_t k = 0; k < near.size(); ++k)
            hint += (k == 0 ? "did you mean '" : k + 1 == near.size() ? " or '" : ", '") + near[k] + "'";
        if (!hint.empty()) hint += "?";
    }
    throw Error(Location{file.file, {}, {}, {}},
                "has no animation '" + name + "'" + (hint.empty() ? "" : " (" + hint + ")") +
                    (names.empty() ? " (it has none)" : " (it has " + quoted_list(names) + ")"));
}

std::size_t find_joint(const CharacterFile& file, const std::string& name) {
    if (const auto j = file.skeleton.find(name)) return *j;
    std::string names;
    for (std::size_t j = 0; j < file.skeleton.size() && j < 12; ++j)
        names += (j == 0 ? "'" : ", '") + file.skeleton.joints[j].name + "'";
    if (file.skeleton.size() > 12) names += ", …";
    throw Error(Location{file.file, {}, {}, {}}, "has no joint '" + name + "' (joints: " + names + ")");
}

GltfOutputCharacter output_character(const CharacterFile& file) {
    GltfOutputCharacter out;
    if (file.document) {
        GltfCharacter c;
        c.name = file.name;
        c.skeleton = file.skeleton;
        c.placement = file.placement;
        c.document = file.document;
        c.document_character = file.document_character;
        out = output_character(c);
    } else {
        out = output_character(file.name, file.skeleton, file.body);
        out.placement = file.placement;
    }
    return out;
}

Take joint_take(const CharacterFile& file, const Clip& clip, std::size_t joint) {
    if (joint >= file.skeleton.size() || clip.joint_count() != file.skeleton.size())
        throw Error(Location{file.file, {}, {}, "animation '" + clip.name + "'"},
                    "joint or clip does not fit the skeleton");
    Take take;
    take.rate_hz = clip.rate_hz;
    take.device = "animation";
    Track track;
    track.id = file.skeleton.joints[joint].name;
    track.character = file.name;
    const glm::dmat4 placement = to_matrix(file.placement);
    std::vector<glm::dmat4> world(file.skeleton.size());
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(file.skeleton, clip.frame(f), world, placement);
        const Transform t = from_matrix(world[joint]);
        Sample s;
        s.t = double(f) / clip.rate_hz;
        s.p = t.translation;
        s.q = t.rotation;
        track.samples.push_back(s);
    }
    take.tracks.push_back(std::move(track));
    return take;
}

} // namespace smd::animation
