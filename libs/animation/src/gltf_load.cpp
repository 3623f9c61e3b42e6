// gltf::load, gltf::load_file (gltf_load.hpp) and smd::animation::glb_json_chunk (gltf.hpp): a glTF
// 2.0 file from its bytes to a tinygltf::Model for the character and ground readers, with the
// structure checks and node transforms they share. Decisions: docs/decisions.md#gltf, and:
//  - The GLB container (header, chunk lengths) is checked before tinygltf sees it: its own check
//    lets a BIN chunk run 8 bytes past the end, and our messages say what is truncated.
//  - The JSON is parsed once more by the project's reading layer first, for a line/column on every
//    error (syntax, 1e999, nesting deeper than json::kMaxDepth, wrong types of what we check) and to
//    reject unsupported extensionsRequired before anything else (KHR_draco_mesh_compression,
//    EXT_meshopt_compression: data we would read is compressed). Required extensions whose data we
//    carry untouched (materials, textures, KHR_mesh_quantization) are accepted.
//  - Resource URIs must name files inside the asset's folder, checked on the JSON and again on the
//    resolved path (links); they are bounded by their size before they are read (kMaxResourceBytes).
//  - Images are not decoded: a custom loader keeps the encoded bytes (data URIs, external files)
//    so they can be embedded again; images in buffer views stay there.
//  - tinygltf calls a skin without inverseBindMatrices an error but loads it: the loader drops
//    that line and the character reader decides (GltfReadOptions); a ground does not care.
#include "gltf_load.hpp"

#include <smd/io.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace smd::animation {

namespace {

using gltf::fail;

std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
        text.pop_back();
    std::string out;
    for (char c : text) {
        if (c == '\n')
            out += "; ";
        else if (c != '\r')
            out += c;
    }
    return out;
}

std::uint32_t le32(std::string_view bytes, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

constexpr std::uint32_t glb_magic = 0x46546C67; // "glTF"
constexpr std::uint32_t chunk_json = 0x4E4F534A;
constexpr std::uint32_t chunk_bin = 0x004E4942;

bool carried_extension(const std::string& name) {
    static const std::set<std::string> carried = {"KHR_texture_transform", "KHR_texture_basisu", "EXT_texture_webp",
                                                  "KHR_mesh_quantization"};
    return carried.count(name) > 0 || (name.rfind("KHR_materials_", 0) == 0 && name != "KHR_materials_variants");
}

// A resource URI of an asset (buffers[].uri, images[].uri) must name a file inside the asset's
// folder: a relative path without ".." components, not absolute, no scheme except data:. A file
// downloaded with a model could otherwise make the tools copy any file they can read ("../../.ssh/
// id_rsa", "/etc/passwd", "file:///...") into the .glb they write.
void check_resource_uri(const json::Json& doc, const char* array, const json::Context& ctx) {
    const auto list = doc.find(array);
    if (list == doc.end() || !list->is_array()) return;
    for (std::size_t i = 0; i < list->size(); ++i) {
        const json::Json& item = (*list)[i];
        if (!item.is_object()) continue;
        const auto uri = item.find("uri");
        if (uri == item.end() || !uri->is_string()) continue;
        const std::string text = uri->get<std::string>();
        if (text.rfind("data:", 0) == 0) continue;
        const std::string where = std::string(array) + "[" + std::to_string(i) + "].uri";
        const auto refuse = [&](const std::string& why) {
            ctx.fail_at(*uri, where, "'" + text + "' " + why + "; resources must be files inside the asset's folder");
        };
        if (text.empty()) refuse("is empty");
        if (text.front() == '/' || text.front() == '\\') refuse("is an absolute path");
        const auto colon = text.find(':');
        if (colon != std::string::npos && text.find_first_of("/\\") > colon) refuse("has a URI scheme");
        std::size_t begin = 0;
        while (begin <= text.size()) {
            const std::size_t end = std::min(text.find_first_of("/\\", begin), text.size());
            const std::string part = text.substr(begin, end - begin);
            if (part == ".." || part == "%2e%2e" || part == "%2E%2E" || part == ".%2e" || part == "%2e.")
                refuse("leaves the asset's folder");
            begin = end + 1;
        }
    }
}

// Syntax, asset version, required extensions and resource URIs, before tinygltf. Strings may be
// as long as the text (a .gltf embeds its buffers as data: URIs); nesting is the layer's bound.
void precheck_json(std::string_view text, const std::string& file, const std::string& where) {
    json::Document parsed;
    try {
        parsed = json::parse_located(text, file, {},
                                     json::Limits{json::kMaxDepth, std::max<std::size_t>(text.size(), 1), text.size()});
    } catch (const Error& e) {
        Location loc = e.location();
        loc.where = where;
        throw Error(std::move(loc), "not valid JSON: " + e.message());
    }
    const json::Context ctx(parsed);
    const json::Json& doc = parsed.root;
    if (!doc.is_object()) ctx.fail_at(doc, where, "the glTF JSON is not an object");
    const auto asset = doc.find("asset");
    if (asset == doc.end() || !asset->is_object() || !asset->contains("version") || !(*asset)["version"].is_string())
        ctx.fail_at(asset == doc.end() ? doc : *asset, where, "no asset.version (not a glTF 2.0 file?)");
    const json::Json& version_value = (*asset)["version"];
    const std::string version = version_value.get<std::string>();
    if (version.rfind("2.", 0) != 0)
        ctx.fail_at(version_value, "asset.version", "glTF version " + version + " (only 2.x is supported)");
    const auto required = doc.find("extensionsRequired");
    if (required != doc.end()) {
        if (!required->is_array()) ctx.fail_at(*required, "extensionsRequired", "not an array");
        for (const auto& name : *required) {
            if (!name.is_string()) ctx.fail_at(name, "extensionsRequired", "not a string");
            const std::string ext = name.get<std::string>();
            if (!carried_extension(ext))
                ctx.fail_at(name, "extensionsRequired", "requires the unsupported extension " + ext);
        }
    }
    check_resource_uri(doc, "buffers", ctx);
    check_resource_uri(doc, "images", ctx);
}

// Whether `path` resolves (symbolic links and "..") to a file inside `base_dir`: the second guard
// behind check_resource_uri (a link inside the folder may still point out of it).
bool inside(const std::string& base_dir, const std::string& path) {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::weakly_canonical(base_dir, ec);
    if (ec) return false;
    const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
    if (ec) return false;
    auto t = target.begin();
    for (const std::filesystem::path& part : base) {
        if (part.empty()) break; // a trailing separator
        if (t == target.end() || part != *t) return false;
        ++t;
    }
    return t != target.end();
}

// tinygltf's file access (FsCallbacks): external URIs only inside `base_dir` ("" = none), never
// writing, at most kMaxResourceBytes for one asset.
struct FsContext {
    std::string base_dir;
    std::uint64_t read_bytes = 0; // of external resources so far
};

bool fs_exists(const std::string& path, void* user) {
    const auto* ctx = static_cast<const FsContext*>(user);
    if (ctx->base_dir.empty()) return false;
    const std::string prefix = ctx->base_dir.back() == '/' ? ctx->base_dir : ctx->base_dir + "/";
    if (path.rfind(prefix, 0) != 0) return false; // tinygltf also tries the working directory
    if (!inside(ctx->base_dir, path)) return false;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* ctx = static_cast<FsContext*>(user);
    if (ctx == nullptr || ctx->base_dir.empty() || !inside(ctx->base_dir, path)) {
        if (err) *err = "outside the asset's folder";
        return false;
    }
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) {
        if (err) *err = "cannot open";
        return false;
    }
    if (size > gltf::kMaxResourceBytes - ctx->read_bytes) {
        if (err)
            *err = std::to_string(size) + " bytes: an asset's external resources are limited to " +
                   smd::internal::format_bytes(gltf::kMaxResourceBytes);
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (err) *err = "cannot open";
        return false;
    }
    out->resize(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
    if (in.bad() || static_cast<std::uintmax_t>(in.gcount()) != size) {
        if (err) *err = "cannot read";
        return false;
    }
    ctx->read_bytes += size;
    return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "the reader does not write files";
    return false;
}

// Keeps images encoded (no decoder is compiled in): bytes of data URIs and external files are
// stored in Image::image with as_is set; images in buffer views stay there.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
    if (image->bufferView >= 0) return true;
    if (bytes != nullptr && size > 0) image->image.assign(bytes, bytes + size);
    image->as_is = true;
    if (image->mimeType.empty() && image->image.size() >= 4) {
        const auto& b = image->image;
        if (b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G')
            image->mimeType = "image/png";
        else if (b[0] == 0xFF && b[1] == 0xD8)
            image->mimeType = "image/jpeg";
    }
    return true;
}

// Images are not needed for a ground: accepted undecoded, not kept.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

// tinygltf's error lines but blank ones and those about a skin without inverseBindMatrices.
std::string filtered_errors(const std::string& err) {
    std::string kept;
    std::istringstream lines(err);
    for (std::string line; std::getline(lines, line);)
        if (line.find("'inverseBindMatrices' property is missing") == std::string::npos && !line.empty())
            kept += line + "\n";
    return kept;
}

template <class T>
void check_optional_index(int index, const std::vector<T>& items, const std::string& file, const std::string& where,
                          const char* what) {
    if (index != -1 && !gltf::valid_index(index, items))
        fail(file, where, std::string(what) + " " + std::to_string(index) + " does not exist");
}

} // namespace

std::string_view glb_json_chunk(std::string_view bytes, const std::string& file) {
    const Location loc{file, {}, {}, "GLB header"};
    if (bytes.size() < 12)
        throw Error(loc, "truncated: " + std::to_string(bytes.size()) + " bytes, a GLB header needs 12");
    if (le32(bytes, 0) != glb_magic) throw Error(loc, "not a binary glTF (.glb): no 'glTF' magic");
    const std::uint32_t version = le32(bytes, 4);
    const std::uint32_t length = le32(bytes, 8);
    if (version != 2) throw Error(loc, "GLB version " + std::to_string(version) + " (only 2 is supported)");
    if (length > bytes.size())
        throw Error(loc, "truncated: the header declares " + std::to_string(length) + " bytes but the file has " +
                             std::to_string(bytes.size()));
    if (length < bytes.size())
        throw Error(loc, "the header declares " + std::to_string(length) + " bytes but the file has " +
                             std::to_string(bytes.size()) + " (trailing data)");
    std::string_view json;
    std::size_t at = 12;
    int index = 0;
    bool have_bin = false;
    while (at < length) {
        const Location chunk_loc{file, {}, {}, "GLB chunk " + std::to_string(index)};
        if (length - at < 8) throw Error(chunk_loc, "truncated chunk header");
        const std::uint32_t chunk_length = le32(bytes, at);
        const std::uint32_t type = le32(bytes, at + 4);
        if (chunk_length > length - at - 8)
            throw Error(chunk_loc, "truncated: the chunk declares " + std::to_string(chunk_length) +
                                       " bytes but only " + std::to_string(length - at - 8) + " follow");
        if (index == 0) {
            if (type != chunk_json) throw Error(chunk_loc, "the first chunk is not JSON");
            if (chunk_length == 0) throw Error(chunk_loc, "empty JSON chunk");
            json = bytes.substr(at + 8, chunk_length);
        } else if (type == chunk_json) {
            throw Error(chunk_loc, "a second JSON chunk");
        } else if (type == chunk_bin) {
            if (have_bin || index != 1) throw Error(chunk_loc, "the BIN chunk must be the second chunk, and only one");
            if (chunk_length % 4 != 0) throw Error(chunk_loc, "the BIN chunk length is not a multiple of 4");
            have_bin = true;
        }
        at += 8 + std::size_t(chunk_length);
        ++index;
    }
    if (index == 0) throw Error(loc, "no JSON chunk");
    return json;
}

namespace gltf {

Loaded load(std::string_view bytes, const std::string& file, const LoadOptions& options) {
    const Location whole{file, {}, {}, {}};
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        throw Error(whole, "too large for a glTF file (4 GiB at most)");
    const bool binary = bytes.size() >= 4 && le32(bytes, 0) == glb_magic;
    if (!binary && bytes.size() >= 4 && bytes.substr(0, 3) == "glT")
        throw Error(Location{file, {}, {}, "GLB header"}, "truncated or corrupt GLB magic");
    if (bytes.empty()) throw Error(whole, "empty file");
    precheck_json(binary ? glb_json_chunk(bytes, file) : bytes, file, binary ? "JSON chunk" : "");

    FsContext context{options.base_dir};
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &context});
    loader.SetImageLoader(options.keep_images ? &keep_encoded_image : &skip_image, nullptr);
    Loaded loaded;
    std::string err, warn;
    bool ok = false;
    try {
        const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
        ok = binary ? loader.LoadBinaryFromMemory(&loaded.model, &err, &warn, data, unsigned(bytes.size()),
                                                  options.base_dir)
                    : loader.LoadASCIIFromString(&loaded.model, &err, &warn, bytes.data(), unsigned(bytes.size()),
                                                 options.base_dir);
    } catch (const std::exception& e) {
        throw Error(whole, std::string("cannot load glTF: ") + e.what());
    }
    err = filtered_errors(err);
    if (!ok || !err.empty()) {
        std::string message = "cannot load glTF: " + one_line(err.empty() ? std::string("unknown error") : err);
        if (options.base_dir.empty() && message.find("File not found") != std::string::npos)
            message += " (external resources are not allowed when reading from memory)";
        throw Error(whole, message);
    }
    if (!warn.empty()) loaded.warnings.push_back(file + ": " + one_line(warn));
    return loaded;
}

std::string resource_folder(const std::string& path) {
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    return folder.empty() ? std::string(".") : folder.string();
}

Loaded load_file(const std::string& path, LoadOptions options) {
    const std::string bytes = read_text(path);
    options.base_dir = resource_folder(path);
    return load(bytes, path, options);
}

void check_buffer_views(const tinygltf::Model& model, const std::string& file, bool strides) {
    for (std::size_t i = 0; i < model.bufferViews.size(); ++i) {
        const tinygltf::BufferView& bv = model.bufferViews[i];
        const std::string where = "buffer view " + std::to_string(i);
        if (!valid_index(bv.buffer, model.buffers))
            fail(file, where, "buffer " + std::to_string(bv.buffer) + " does not exist");
        const std::size_t size = model.buffers[std::size_t(bv.buffer)].data.size();
        if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
            fail(file, where,
                 "bytes " + std::to_string(bv.byteOffset) + ".." +
                     std::to_string(std::uint64_t(bv.byteOffset) + bv.byteLength) + " are outside buffer " +
                     std::to_string(bv.buffer) + " (" + std::to_string(size) + " bytes)");
        if (strides && bv.byteStride != 0 && (bv.byteStride < 4 || bv.byteStride > 252))
            fail(file, where, "byteStride " + std::to_string(bv.byteStride) + " outside 4..252");
    }
}

void check_structure(const tinygltf::Model& model, const std::string& file) {
    for (std::size_t i = 0; i < model.buffers.size(); ++i)
        if (model.buffers[i].data.empty()) fail(file, "buffer " + std::to_string(i), "no data");
    check_buffer_views(model, file, true);
    for (std::size_t i = 0; i < model.accessors.size(); ++i)
        check_accessor(model, int(i), file, "accessor " + std::to_string(i));
    for (std::size_t i = 0; i < model.images.size(); ++i)
        check_optional_index(model.images[i].bufferView, model.bufferViews, file, "image " + std::to_string(i),
                             "buffer view");
    for (std::size_t i = 0; i < model.textures.size(); ++i) {
        check_optional_index(model.textures[i].source, model.images, file, "texture " + std::to_string(i), "image");
        check_optional_index(model.textures[i].sampler, model.samplers, file, "texture " + std::to_string(i),
                             "sampler");
    }
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        const tinygltf::Material& m = model.materials[i];
        const std::string where = "material " + std::to_string(i);
        for (int t :
             {m.pbrMetallicRoughness.baseColorTexture.index, m.pbrMetallicRoughness.metallicRoughnessTexture.index,
              m.normalTexture.index, m.occlusionTexture.index, m.emissiveTexture.index})
            check_optional_index(t, model.textures, file, where, "texture");
    }
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        const tinygltf::Mesh& mesh = model.meshes[i];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = mesh.primitives[p];
            const std::string where = "mesh " + std::to_string(i) + ", primitive " + std::to_string(p);
            for (const auto& [name, accessor] : prim.attributes)
                if (!valid_index(accessor, model.accessors))
                    fail(file, where,
                         "attribute " + name + ": accessor " + std::to_string(accessor) + " does not exist");
            check_optional_index(prim.indices, model.accessors, file, where, "indices accessor");
            check_optional_index(prim.material, model.materials, file, where, "material");
            for (const auto& target : prim.targets)
                for (const auto& [name, accessor] : target)
                    if (!valid_index(accessor, model.accessors))
                        fail(file, where,
                             "morph target " + name + ": accessor " + std::to_string(accessor) + " does not exist");
        }
    }
    for (std::size_t i = 0; i < model.skins.size(); ++i) {
        const tinygltf::Skin& skin = model.skins[i];
        const std::string where =
            "skin " + std::to_string(i) + (skin.name.empty() ? "" : " (" + in_quotes(skin.name) + ")");
        if (skin.joints.empty()) fail(file, where, "no joints");
        std::set<int> seen;
        for (int j : skin.joints) {
            if (!valid_index(j, model.nodes)) fail(file, where, "joint node " + std::to_string(j) + " does not exist");
            if (!seen.insert(j).second) fail(file, where, "joint node " + std::to_string(j) + " is listed twice");
        }
        check_optional_index(skin.inverseBindMatrices, model.accessors, file, where, "inverseBindMatrices accessor");
        check_optional_index(skin.skeleton, model.nodes, file, where, "skeleton node");
    }
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        const tinygltf::Node& node = model.nodes[i];
        const std::string where = node_label(model, i);
        check_optional_index(node.mesh, model.meshes, file, where, "mesh");
        check_optional_index(node.skin, model.skins, file, where, "skin");
        if (node.skin != -1 && node.mesh == -1) fail(file, where, "has a skin but no mesh");
    }
    for (std::size_t i = 0; i < model.scenes.size(); ++i)
        for (int n : model.scenes[i].nodes)
            if (!valid_index(n, model.nodes))
                fail(file, "scene " + std::to_string(i), "node " + std::to_string(n) + " does not exist");
}

bool all_finite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double x) { return std::isfinite(x); });
}

glm::dmat4 to_dmat4(const std::vector<double>& values, std::size_t at) {
    glm::dmat4 m(1.0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            m[c][r] = values[at + std::size_t(c) * 4 + std::size_t(r)];
    return m;
}

NodeTransform node_transform(const tinygltf::Node& node, const std::string& file, const std::string& where) {
    NodeTransform t;
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16 || !all_finite(node.matrix)) fail(file, where, "matrix must be 16 finite numbers");
        t.matrix = to_dmat4(node.matrix, 0);
        return t;
    }
    if (!node.translation.empty()) {
        if (node.translation.size() != 3 || !all_finite(node.translation))
            fail(file, where, "translation must be 3 finite numbers");
        t.translation = glm::dvec3(node.translation[0], node.translation[1], node.translation[2]);
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4 || !all_finite(node.rotation))
            fail(file, where, "rotation must be 4 finite numbers");
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        const double len = glm::length(q);
        if (!(len > 1e-6)) fail(file, where, "rotation is not a unit quaternion");
        t.rotation = q / len;
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3 || !all_finite(node.scale)) fail(file, where, "scale must be 3 finite numbers");
        t.scale = glm::dvec3(node.scale[0], node.scale[1], node.scale[2]);
    }
    return t;
}

} // namespace gltf
} // namespace smd::animation
