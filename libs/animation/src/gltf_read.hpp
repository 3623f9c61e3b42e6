#pragma once
// The character reader's stages after gltf::load (parse_gltf in gltf_read.cpp runs them in this
// order): read_characters (gltf_characters.cpp) turns a loaded document's skins into characters,
// read_animations (gltf_animations.cpp) its animations into their clips, warn_uncarried names what
// no character carries.

#include "gltf_internal.hpp"

#include <string>
#include <vector>

namespace smd::animation::gltf {

// Fills doc.parent (rejecting several parents and cycles), doc.node_names and doc.characters, and
// returns one GltfCharacter per character (name, skeleton, placement, document_character; no clips,
// no document yet). Warnings (a skin without inverse bind matrices, differing ones) are appended.
std::vector<GltfCharacter> read_characters(GltfDocument::Impl& doc, const GltfReadOptions& options,
                                           std::vector<std::string>& warnings);

// Which character carries each node (its joints, skinned mesh nodes, and the joints' other
// descendants), for weights channels and warnings; -1 for none.
std::vector<int> carriers(const GltfDocument::Impl& doc);

// Appends to each of `characters` (doc.characters' order) the clips of the document's animations
// that move it; channels it cannot use are warned about, bad animation data throws smd::Error.
void read_animations(const GltfDocument::Impl& doc, std::vector<GltfCharacter>& characters,
                     std::vector<std::string>& warnings);

// Warns about meshes on nodes no character carries, and about a file without skins.
void warn_uncarried(const GltfDocument::Impl& doc, std::vector<std::string>& warnings);

} // namespace smd::animation::gltf
