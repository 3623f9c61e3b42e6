#pragma once
// glTF 2.0 input and output (docs/formats.md#transferred-scene--glb-written-by-smd-transfer).
// Reading turns every skin (or group of skins sharing joints) of a .glb / .gltf into a character: a
// Skeleton and one RawClip per animation that moves it. The source document stays attached to the
// character, opaque, so that its meshes, materials, textures, skins and morph targets go unchanged
// into the files we write. Writing puts one or more characters — read ones, or generated skeletons
// with SkinnedMesh bodies — into one .glb with their animations sampled uniformly, plus optional
// debugging polylines.
//
// Contracts (inverse bind matrices required unless GltfReadOptions allows them, unsupported required
// extensions refused by name, a placement node above every written character that reading gives back
// as its placement, skin weights renormalized on write and counted in WriteReport):
// docs/decisions.md#gltf; details in src/gltf_load.cpp, gltf_characters.cpp and gltf_write.cpp.

#include <smd/animation/clip.hpp>
#include <smd/animation/mesh.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/animation/transform.hpp>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace smd::animation {

// A parsed glTF file, kept whole (opaque; its meshes, materials, textures, images, skins and morph
// targets are copied unchanged into written files). Immutable and shareable.
class GltfDocument {
public:
    struct Impl;
    explicit GltfDocument(std::unique_ptr<Impl> impl);
    GltfDocument(const GltfDocument&) = delete;
    GltfDocument& operator=(const GltfDocument&) = delete;
    ~GltfDocument();

    // The file as named when read (messages name it).
    const std::string& file() const;
    const Impl& impl() const { return *m_impl; }

private:
    std::unique_ptr<Impl> m_impl;
};

struct GltfCharacter {
    // The file's stem when it has one character; else the skin's name, the top joint's name or
    // "<stem>_<k>" (unique within the file). Our own files: the placement node's name.
    std::string name;
    // Skin joints of every skin of the character plus their ancestors up to the scene root,
    // parents first (node-tree pre-order). Names are the nodes' names, made unique across the file:
    // unnamed nodes become "node_<index>", repeated names get "_2", "_3"... (joints keep their name
    // before other nodes do).
    Skeleton skeleton;
    // One clip per glTF animation with at least one channel on this character; names unique within
    // the character ("animation_<index>" for unnamed ones). Morph-weight channels on the
    // character's mesh nodes come as RawWeightsTrack, node named as above.
    std::vector<RawClip> clips;
    // The placement node's transform when the file was written by write_glb, else identity.
    Transform placement;
    // Where the body (meshes, skins, materials) comes from, and which of its characters this is.
    std::shared_ptr<const GltfDocument> document;
    std::size_t document_character = 0;
};

struct GltfReadOptions {
    // glTF 2.0 implies identity inverse bind matrices for a skin without them, which in practice is
    // an authoring error (the mesh collapses onto the joints): rejected unless this is set, in which
    // case identity is used and a warning says so.
    bool allow_missing_inverse_bind_matrices = false;
    // Only for parse_gltf: the folder external URIs (.bin files, images) are resolved in. Empty
    // means external resources are not allowed (an error names the URI); data URIs always work.
    std::string base_dir;
};

struct GltfFile {
    std::string file;
    std::vector<GltfCharacter> characters;
    // Things read but not carried or not understood (animation channels on nodes of no character,
    // nodes outside every character, ...), one located sentence each.
    std::vector<std::string> warnings;
};

// Reads a .glb or .gltf (detected by content, not by name); external .bin files and images are
// resolved next to it. Throws smd::Error naming the file and the element for malformed containers
// or JSON, truncated or missing buffers, accessors outside their buffers, unsupported required
// extensions, bad hierarchies (cycles, several parents), bad skins and bad animation data.
GltfFile read_gltf(const std::string& path, const GltfReadOptions& options = {});
// The same from bytes in memory; `source` names them in messages.
GltfFile parse_gltf(std::string_view bytes, const std::string& source, const GltfReadOptions& options = {});

// The JSON chunk of a binary glTF (.glb), after its container is checked (glTF 2.0 §4.4): the
// "glTF" magic, version 2, a declared length equal to the bytes', a first chunk of JSON, at most
// one BIN chunk and second, every chunk inside the file. For readers of a .glb's JSON that do not
// load it (smd-view); read_gltf checks the same. Throws smd::Error naming `file` and the header
// or chunk.
std::string_view glb_json_chunk(std::string_view bytes, const std::string& file);

// --- writing ------------------------------------------------------------------------------------

struct GltfAnimation {
    Clip clip;               // joint_count == the character's skeleton size
    std::string extras_json; // a JSON object for the animation's extras ("" for none)
};

struct GltfOutputCharacter {
    std::string name; // unique in the file (made unique with "_2"... when not)
    // The body: a read character's document (its meshes, skins, materials are carried) or, when
    // null, `meshes` skinned to `skeleton` (generated characters).
    std::shared_ptr<const GltfDocument> document;
    std::size_t document_character = 0;
    // With a document: its character's joints, same names and order (rest transforms may differ:
    // they become the nodes' TRS). Generated: any valid skeleton, inverse_bind used for the skin.
    Skeleton skeleton;
    std::vector<SkinnedMesh> meshes;
    Transform placement; // of the character's placement node in the scene
    // The first one is the character's sequence (it also goes into "scene", see GltfOutput).
    std::vector<GltfAnimation> animations;
};

// A read character's body, skeleton, name and placement, without animations.
GltfOutputCharacter output_character(const GltfCharacter& character);
// A generated body.
GltfOutputCharacter output_character(std::string name, Skeleton skeleton, std::vector<SkinnedMesh> meshes);

// A debugging curve (the doodle, a transferred trajectory) as a LINE_STRIP mesh, world space.
struct GltfPolyline {
    std::string name;
    std::vector<glm::dvec3> points;          // at least 2
    glm::vec4 color{1.0f, 0.3f, 0.1f, 1.0f}; // linear RGBA
};

// A static surface (the ground a scene was transferred onto), world space: triangles as
// consecutive triples of points (flat-shaded: each gets its face normal).
struct GltfSurface {
    std::string name;
    std::vector<glm::dvec3> triangle_points;   // 3 per triangle, at least one triangle
    glm::vec4 color{0.45f, 0.50f, 0.42f, 1.0f}; // linear RGBA
};

struct GltfOutput {
    std::vector<GltfOutputCharacter> characters;
    std::vector<GltfPolyline> polylines;
    std::vector<GltfSurface> surfaces;
    // With several characters an animation named "scene" plays every character's first animation
    // together (it reuses their samplers' data); this is its extras ("" for none).
    std::string scene_extras_json;
    // Write "scene" with a single character too (a sequence file always has one:
    // docs/formats.md#transferred-scene--glb-written-by-smd-transfer).
    bool always_scene = false;
    std::string generator = "smd";
};

struct GltfWriteOptions {
    // Write translation/rotation/scale channels for every joint, not only for those whose value
    // leaves the rest pose in some frame.
    bool all_channels = false;
};

struct WriteReport {
    std::size_t bytes = 0;             // size of the .glb
    std::size_t repaired_vertices = 0; // skin weights renormalized (sum ≠ 1, negative, all zero)
    std::size_t channels = 0;          // animation channels written (all animations)
    std::vector<std::string> warnings;
};

// The .glb bytes for the output (validates everything first: throws smd::Error naming the
// character / animation / joint).
std::string format_glb(const GltfOutput& output, const GltfWriteOptions& options = {}, WriteReport* report = nullptr);
// The node names write_glb gives the output's characters' joints: per character, per skeleton joint
// (joint names several characters share get the character's name in front, "knight_Head").
std::vector<std::vector<std::string>> written_joint_names(const GltfOutput& output);

// format_glb, then written atomically (temp file + rename, see smd::write_text_atomic).
WriteReport write_glb(const GltfOutput& output, const std::string& path, const GltfWriteOptions& options = {});

} // namespace smd::animation
