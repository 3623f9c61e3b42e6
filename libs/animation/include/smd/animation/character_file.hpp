#pragma once
// One entry point for animated characters on disk, whatever the format: a .glb / .gltf (the first
// character, or the one named) or a BVH file (its skeleton, with a generated bone-capsule body so
// that viewers show it). What smd-stylize, smd-extract and smd-transfer read.

#include <smd/animation/clip.hpp>
#include <smd/animation/gltf.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/take.hpp>

#include <memory>
#include <string>
#include <vector>

namespace smd::animation {

struct CharacterFile {
    std::string file;
    std::string name;
    Skeleton skeleton; // inverse bind matrices set (BVH: from the rest pose)
    std::vector<RawClip> clips;
    Transform placement;
    // glTF: the source document (meshes carried into output); BVH: null, and `body` is generated.
    std::shared_ptr<const GltfDocument> document;
    std::size_t document_character = 0;
    std::vector<SkinnedMesh> body;
    double native_rate_hz = 30.0; // BVH: 1 / frame time; glTF: 30 (keys have no rate)
    std::vector<std::string> warnings;
};

// Reads a .bvh (by extension, case-insensitive) or glTF (anything else: detected by content).
// `character`: the glTF character to take ("" = the first). Throws smd::Error naming the file.
CharacterFile read_character_file(const std::string& path, const std::string& character = "");

// The clip called `name`; throws smd::Error naming the file and listing the clips it has.
const RawClip& find_clip(const CharacterFile& file, const std::string& name);
// The joint called `name`; throws smd::Error naming the file and listing a few joint names.
std::size_t find_joint(const CharacterFile& file, const std::string& name);

// The output character of a file: its body (carried or generated), skeleton and placement.
GltfOutputCharacter output_character(const CharacterFile& file);

// A joint's world trajectory over a clip as a one-track take (positions and orientations at the
// clip's frames, the character's placement applied): a mocap hand studied as a doodle (Fig. 5.16).
Take joint_take(const CharacterFile& file, const Clip& clip, std::size_t joint);

} // namespace smd::animation
