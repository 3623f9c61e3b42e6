// read_gltf and parse_gltf (gltf.hpp): a .glb / .gltf read as characters, in stages — gltf::load
// (gltf_load.cpp: container, JSON pre-check, tinygltf, resource policy), gltf::check_structure,
// gltf::read_characters (gltf_characters.cpp: skins into skeletons), gltf::read_animations
// (gltf_animations.cpp: channels into clips) — with the parsed document kept attached to the
// characters so that gltf_write.cpp can carry their meshes, materials and skins unchanged.
//
// tinygltf parses; everything we then use is checked first (every accessor, buffer view and index
// the reader or the writer follows, at load), because tinygltf trusts indices and sizes.
#include "gltf_read.hpp"
#include "gltf_load.hpp"

#include <smd/io.hpp>

#include <memory>
#include <utility>

namespace smd::animation {

GltfDocument::GltfDocument(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
GltfDocument::~GltfDocument() = default;
const std::string& GltfDocument::file() const { return m_impl->file; }

GltfFile parse_gltf(std::string_view bytes, const std::string& source, const GltfReadOptions& options) {
    auto impl = std::make_unique<GltfDocument::Impl>();
    impl->file = source;
    gltf::Loaded loaded = gltf::load(bytes, source, gltf::LoadOptions{options.base_dir});
    impl->model = std::move(loaded.model);
    gltf::check_structure(impl->model, source);

    GltfFile result;
    result.file = source;
    result.warnings = std::move(loaded.warnings);
    result.characters = gltf::read_characters(*impl, options, result.warnings);
    gltf::read_animations(*impl, result.characters, result.warnings);
    gltf::warn_uncarried(*impl, result.warnings);
    const std::shared_ptr<const GltfDocument> document = std::make_shared<const GltfDocument>(std::move(impl));
    for (GltfCharacter& ch : result.characters)
        ch.document = document;
    return result;
}

GltfFile read_gltf(const std::string& path, const GltfReadOptions& options) {
    const std::string bytes = read_text(path);
    GltfReadOptions resolved = options;
    resolved.base_dir = gltf::resource_folder(path);
    return parse_gltf(bytes, path, resolved);
}

} // namespace smd::animation
