// glTF 2.0 reader (Khronos glTF 2.0 specification §3.7 skins, §3.11 animations, §4.4 GLB): skins
// become characters (Skeleton + one RawClip per animation), the parsed document stays attached so
// that gltf_write.cpp can carry meshes, materials and skins unchanged. tinygltf parses; everything
// we then use is checked here first, because tinygltf trusts indices and sizes.
//
// Decisions:
//  - The GLB container (header, chunk lengths) is checked before tinygltf sees it: its own check
//    lets a BIN chunk run 8 bytes past the end, and our messages say what is truncated.
//  - The JSON is parsed once more by the project's reading layer first, for a line/column on every
//    error (syntax, 1e999, nesting deeper than json::kMaxDepth, wrong types of what we check) and to
//    reject unsupported extensionsRequired before anything else (KHR_draco_mesh_compression,
//    EXT_meshopt_compression: data we would read is compressed). Required extensions whose data we
//    carry untouched (materials, textures, KHR_mesh_quantization) are accepted.
//  - Every accessor, buffer view, and index the reader or the writer follows is bounds-checked at
//    load (accessor count × stride inside the view, view inside the buffer, sparse parts too).
//  - Skins sharing a joint (RobotExpressive's two skins) are one character. The skeleton is the
//    skins' joints plus all their ancestors, in node-tree pre-order (parents first).
//  - A skin without inverseBindMatrices is an error (the spec implies identity, which is almost
//    always an authoring mistake) unless GltfReadOptions::allow_missing_inverse_bind_matrices.
//    Joints that are in no skin (ancestors) get the inverse of their rest world matrix.
//  - Node names are made unique file-wide, joints first: unnamed nodes "node_<i>", repeats "_2"...
//  - Images are not decoded: a custom loader keeps the encoded bytes (data URIs, external files)
//    so they can be embedded again; images in buffer views stay there.
//  - The placement node write_glb puts above each character (extras {"smd":"character"}) is not a
//    joint when read back: it gives the character's name and placement.
#include "gltf_internal.hpp"
#include "unique_name.hpp"

#include <smd/animation/pose.hpp>
#include <smd/io.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

namespace smd::animation {

GltfDocument::GltfDocument(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
GltfDocument::~GltfDocument() = default;
const std::string& GltfDocument::file() const { return m_impl->file; }

namespace gltf {

void fail(const std::string& file, const std::string& where, const std::string& message) {
    throw Error(Location{file, {}, {}, where}, message);
}

std::size_t component_size(int component_type) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

std::size_t component_count(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
    }
}

namespace {

// Accessors without a buffer view are all zeros (plus sparse values); cap what they may allocate.
constexpr std::uint64_t max_values_without_view = 1u << 22;

double decode_component(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        std::int8_t v = 0;
        std::memcpy(&v, p, 1);
        return normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
        std::uint8_t v = 0;
        std::memcpy(&v, p, 1);
        return normalized ? double(v) / 255.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        std::int16_t v = 0;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v = 0;
        std::memcpy(&v, p, 2);
        return normalized ? double(v) / 65535.0 : double(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t v = 0;
        std::memcpy(&v, p, 4);
        return normalized ? double(v) / 4294967295.0 : double(v);
    }
    default: {
        float v = 0.0f;
        std::memcpy(&v, p, 4);
        return double(v);
    }
    }
}

// The bytes [offset, offset + size) of a buffer view, checked; `what` names the user.
const unsigned char* view_bytes(const tinygltf::Model& model, int view, std::uint64_t offset, std::uint64_t size,
                                const std::string& file, const std::string& what) {
    if (view < 0 || std::size_t(view) >= model.bufferViews.size())
        fail(file, what, "buffer view " + std::to_string(view) + " does not exist");
    const tinygltf::BufferView& bv = model.bufferViews[std::size_t(view)];
    if (offset > bv.byteLength || size > bv.byteLength - offset)
        fail(file, what,
             "needs bytes " + std::to_string(offset) + ".." + std::to_string(offset + size) + " of buffer view " +
                 std::to_string(view) + ", which has " + std::to_string(bv.byteLength));
    const tinygltf::Buffer& buffer = model.buffers[std::size_t(bv.buffer)]; // checked at load
    return buffer.data.data() + bv.byteOffset + offset;
}

AccessorData load_accessor(const tinygltf::Model& model, int index, const std::string& file, const std::string& what,
                           bool decode) {
    const std::string where = what + " (accessor " + std::to_string(index) + ")";
    if (index < 0 || std::size_t(index) >= model.accessors.size())
        fail(file, what, "accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
    const std::size_t csize = component_size(a.componentType);
    const std::size_t ncomp = component_count(a.type);
    if (csize == 0) fail(file, where, "unknown componentType " + std::to_string(a.componentType));
    if (ncomp == 0) fail(file, where, "unknown type " + std::to_string(a.type));
    if (a.count == 0) fail(file, where, "count must be at least 1");
    const std::uint64_t count = a.count;
    const std::uint64_t elem = csize * ncomp;
    AccessorData data;
    data.count = a.count;
    data.components = ncomp;
    if (a.bufferView >= 0) {
        if (std::size_t(a.bufferView) >= model.bufferViews.size())
            fail(file, where, "buffer view " + std::to_string(a.bufferView) + " does not exist");
        const tinygltf::BufferView& bv = model.bufferViews[std::size_t(a.bufferView)];
        const std::uint64_t stride = bv.byteStride != 0 ? bv.byteStride : elem;
        if (stride < elem) fail(file, where, "byteStride " + std::to_string(stride) + " is smaller than an element");
        if (count > (std::numeric_limits<std::uint64_t>::max() / 2) / stride)
            fail(file, where, "count " + std::to_string(count) + " is too large");
        const std::uint64_t span = stride * (count - 1) + elem;
        const unsigned char* base = view_bytes(model, a.bufferView, a.byteOffset, span, file, where);
        if (decode) {
            data.values.resize(count * ncomp);
            for (std::uint64_t i = 0; i < count; ++i)
                for (std::size_t c = 0; c < ncomp; ++c)
                    data.values[i * ncomp + c] =
                        decode_component(base + i * stride + c * csize, a.componentType, a.normalized);
        }
    } else {
        if (count * ncomp > max_values_without_view)
            fail(file, where, "count " + std::to_string(count) + " is too large for an accessor without buffer view");
        if (decode) data.values.assign(count * ncomp, 0.0);
    }
    if (a.sparse.isSparse) {
        if (a.sparse.count < 1 || std::uint64_t(a.sparse.count) > count)
            fail(file, where,
                 "sparse count " + std::to_string(a.sparse.count) + " outside 1.." + std::to_string(count));
        if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
            fail(file, where, "negative sparse byteOffset");
        const std::size_t isize = component_size(a.sparse.indices.componentType);
        if (isize == 0 || a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
            a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
            a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail(file, where, "sparse indices must be unsigned integers");
        const std::uint64_t n = std::uint64_t(a.sparse.count);
        const unsigned char* indices =
            view_bytes(model, a.sparse.indices.bufferView, std::uint64_t(a.sparse.indices.byteOffset), n * isize, file,
                       where + ", sparse indices");
        const unsigned char* values =
            view_bytes(model, a.sparse.values.bufferView, std::uint64_t(a.sparse.values.byteOffset), n * elem, file,
                       where + ", sparse values");
        for (std::uint64_t k = 0; k < n; ++k) {
            const double target = decode_component(indices + k * isize, a.sparse.indices.componentType, false);
            if (target >= double(count))
                fail(file, where,
                     "sparse index " + std::to_string(std::uint64_t(target)) + " is not below count " +
                         std::to_string(count));
            if (!decode) continue;
            const std::size_t i = std::size_t(target);
            for (std::size_t c = 0; c < ncomp; ++c)
                data.values[i * ncomp + c] =
                    decode_component(values + k * elem + c * csize, a.componentType, a.normalized);
        }
    }
    return data;
}

} // namespace

AccessorData read_accessor(const tinygltf::Model& model, int accessor, const std::string& file,
                           const std::string& what) {
    return load_accessor(model, accessor, file, what, true);
}

void check_accessor(const tinygltf::Model& model, int accessor, const std::string& file, const std::string& what) {
    load_accessor(model, accessor, file, what, false);
}

} // namespace gltf

namespace {

using gltf::fail;
using Impl = GltfDocument::Impl;

std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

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

// --- containers ---------------------------------------------------------------------------------

std::uint32_t le32(std::string_view bytes, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

constexpr std::uint32_t glb_magic = 0x46546C67; // "glTF"
constexpr std::uint32_t chunk_json = 0x4E4F534A;
constexpr std::uint32_t chunk_bin = 0x004E4942;

// Checks the GLB header and chunk table (glTF 2.0 §4.4); returns the JSON chunk.
std::string_view check_glb(std::string_view bytes, const std::string& file) {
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
void precheck_json_impl(std::string_view text, const std::string& file, const std::string& where) {
    json::Document parsed;
    try {
        parsed = json::parse_located(text, file, {}, json::Limits{json::kMaxDepth, std::max<std::size_t>(text.size(), 1), text.size()});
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

// --- tinygltf callbacks -------------------------------------------------------------------------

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
        if (part.empty()) break;  // a trailing separator
        if (t == target.end() || part != *t) return false;
        ++t;
    }
    return t != target.end();
}

bool fs_exists(const std::string& path, void* user) {
    const auto* ctx = static_cast<const gltf::FsContext*>(user);
    if (ctx->base_dir.empty()) return false;
    const std::string prefix = ctx->base_dir.back() == '/' ? ctx->base_dir : ctx->base_dir + "/";
    if (path.rfind(prefix, 0) != 0) return false; // tinygltf also tries the working directory
    if (!inside(ctx->base_dir, path)) return false;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* ctx = static_cast<gltf::FsContext*>(user);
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

} // namespace

namespace gltf {
void precheck_json(std::string_view text, const std::string& file, const std::string& where) {
    precheck_json_impl(text, file, where);
}
tinygltf::FsCallbacks file_callbacks(FsContext& context) {
    return tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &context};
}
} // namespace gltf

std::string_view glb_json_chunk(std::string_view bytes, const std::string& file) { return check_glb(bytes, file); }

namespace {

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

// --- structure checks -----------------------------------------------------------------------------

template <class T>
bool valid_index(int index, const std::vector<T>& items) {
    return index >= 0 && std::size_t(index) < items.size();
}

template <class T>
void check_optional_index(int index, const std::vector<T>& items, const std::string& file, const std::string& where,
                          const char* what) {
    if (index != -1 && !valid_index(index, items))
        fail(file, where, std::string(what) + " " + std::to_string(index) + " does not exist");
}

std::string node_label(const tinygltf::Model& model, std::size_t n) {
    const std::string& name = model.nodes[n].name;
    return "node " + std::to_string(n) + (name.empty() ? "" : " (" + in_quotes(name) + ")");
}

void check_structure(const tinygltf::Model& model, const std::string& file) {
    for (std::size_t i = 0; i < model.buffers.size(); ++i)
        if (model.buffers[i].data.empty()) fail(file, "buffer " + std::to_string(i), "no data");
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
        if (bv.byteStride != 0 && (bv.byteStride < 4 || bv.byteStride > 252))
            fail(file, where, "byteStride " + std::to_string(bv.byteStride) + " outside 4..252");
    }
    for (std::size_t i = 0; i < model.accessors.size(); ++i)
        gltf::check_accessor(model, int(i), file, "accessor " + std::to_string(i));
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

// Parents from children lists; rejects bad indices, several parents and cycles.
std::vector<int> parents(const tinygltf::Model& model, const std::string& file) {
    const std::size_t n = model.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i)
        for (int c : model.nodes[i].children) {
            if (!valid_index(c, model.nodes))
                fail(file, node_label(model, i), "child " + std::to_string(c) + " does not exist");
            if (std::size_t(c) == i) fail(file, node_label(model, i), "is its own child");
            if (parent[std::size_t(c)] != -1)
                fail(file, node_label(model, std::size_t(c)),
                     "has two parents (nodes " + std::to_string(parent[std::size_t(c)]) + " and " + std::to_string(i) +
                         ")");
            parent[std::size_t(c)] = int(i);
        }
    std::vector<char> ok(n, 0), on_path(n, 0);
    std::vector<std::size_t> path;
    for (std::size_t i = 0; i < n; ++i) {
        path.clear();
        int j = int(i);
        while (j != -1 && !ok[std::size_t(j)]) {
            if (on_path[std::size_t(j)])
                fail(file, node_label(model, std::size_t(j)), "is part of a cycle of children");
            on_path[std::size_t(j)] = 1;
            path.push_back(std::size_t(j));
            j = parent[std::size_t(j)];
        }
        for (std::size_t k : path) {
            ok[k] = 1;
            on_path[k] = 0;
        }
    }
    return parent;
}

// All nodes in pre-order: roots in index order, children in their listed order.
std::vector<int> preorder(const tinygltf::Model& model, const std::vector<int>& parent) {
    std::vector<int> order;
    order.reserve(model.nodes.size());
    std::vector<int> stack;
    for (std::size_t r = 0; r < model.nodes.size(); ++r) {
        if (parent[r] != -1) continue;
        stack.push_back(int(r));
        while (!stack.empty()) {
            const int n = stack.back();
            stack.pop_back();
            order.push_back(n);
            const auto& children = model.nodes[std::size_t(n)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it)
                stack.push_back(*it);
        }
    }
    return order;
}

std::vector<std::string> unique_names(const tinygltf::Model& model, const std::vector<char>& is_joint) {
    const std::size_t n = model.nodes.size();
    std::vector<std::string> names(n);
    std::set<std::string> taken;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < n; ++i) {
            const bool joints_pass = pass == 0;
            if (bool(is_joint[i]) != joints_pass) continue;
            const std::string& name = model.nodes[i].name;
            if (!name.empty() && taken.insert(name).second) names[i] = name;
        }
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < n; ++i) {
            const bool joints_pass = pass == 0;
            if (bool(is_joint[i]) != joints_pass || !names[i].empty()) continue;
            names[i] = unique_name(model.nodes[i].name.empty() ? "node_" + std::to_string(i) : model.nodes[i].name,
                                   taken);
        }
    return names;
}

bool finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

Transform node_transform(const tinygltf::Node& node, const std::string& file, const std::string& where) {
    Transform t;
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16 || !finite(node.matrix)) fail(file, where, "matrix must be 16 finite numbers");
        glm::dmat4 m(1.0);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                m[c][r] = node.matrix[std::size_t(c) * 4 + std::size_t(r)];
        return from_matrix(m);
    }
    if (!node.translation.empty()) {
        if (node.translation.size() != 3 || !finite(node.translation))
            fail(file, where, "translation must be 3 finite numbers");
        t.translation = {node.translation[0], node.translation[1], node.translation[2]};
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4 || !finite(node.rotation)) fail(file, where, "rotation must be 4 finite numbers");
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        const double len = glm::length(q);
        if (!(len > 1e-6)) fail(file, where, "rotation is not a unit quaternion");
        t.rotation = q / len;
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3 || !finite(node.scale)) fail(file, where, "scale must be 3 finite numbers");
        t.scale = {node.scale[0], node.scale[1], node.scale[2]};
    }
    return t;
}

bool is_placement_node(const tinygltf::Node& node) {
    if (!node.extras.IsObject() || !node.extras.Has("smd")) return false;
    const tinygltf::Value& v = node.extras.Get("smd");
    return v.IsString() && v.Get<std::string>() == "character";
}

struct UnionFind {
    std::vector<std::size_t> up;
    explicit UnionFind(std::size_t n) : up(n) { std::iota(up.begin(), up.end(), std::size_t{0}); }
    std::size_t find(std::size_t x) {
        while (up[x] != x)
            x = up[x] = up[up[x]];
        return x;
    }
    void join(std::size_t a, std::size_t b) { up[find(a)] = find(b); }
};

std::string file_stem(const std::string& source) {
    std::string stem = std::filesystem::path(source).stem().string();
    return stem.empty() ? std::string("character") : stem;
}

glm::dmat4 to_dmat4(const std::vector<double>& v, std::size_t at) {
    glm::dmat4 m(1.0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            m[c][r] = v[at + std::size_t(c) * 4 + std::size_t(r)];
    return m;
}

// --- characters ---------------------------------------------------------------------------------

struct Reader {
    const std::string& file;
    const GltfReadOptions& options;
    Impl& doc;
    GltfFile& out;
    std::vector<Skeleton> skeletons;
    std::vector<Transform> placements;
    std::map<int, gltf::AccessorData> cache;

    const gltf::AccessorData& accessor(int index, const std::string& what) {
        const auto it = cache.find(index);
        if (it != cache.end()) return it->second;
        return cache.emplace(index, gltf::read_accessor(doc.model, index, file, what)).first->second;
    }

    void build_characters() {
        const tinygltf::Model& model = doc.model;
        const std::size_t nskins = model.skins.size();
        std::vector<char> is_joint(model.nodes.size(), 0);
        UnionFind groups(nskins);
        std::map<int, std::size_t> joint_skin;
        for (std::size_t s = 0; s < nskins; ++s)
            for (int j : model.skins[s].joints) {
                is_joint[std::size_t(j)] = 1;
                const auto [it, fresh] = joint_skin.emplace(j, s);
                if (!fresh) groups.join(s, it->second);
            }
        doc.node_names = unique_names(model, is_joint);
        const std::vector<int> order = preorder(model, doc.parent);

        std::map<std::size_t, std::size_t> group_character;
        for (std::size_t s = 0; s < nskins; ++s) {
            const auto [it, fresh] = group_character.emplace(groups.find(s), doc.characters.size());
            if (fresh) doc.characters.emplace_back();
            doc.characters[it->second].skins.push_back(int(s));
        }
        for (std::size_t n = 0; n < model.nodes.size(); ++n) {
            const int skin = model.nodes[n].skin;
            if (skin >= 0)
                doc.characters[group_character[groups.find(std::size_t(skin))]].skinned_nodes.push_back(int(n));
        }
        for (Impl::Character& ch : doc.characters)
            build_skeleton(ch, order);
        name_characters();
    }

    void build_skeleton(Impl::Character& ch, const std::vector<int>& order) {
        const tinygltf::Model& model = doc.model;
        std::vector<char> in(model.nodes.size(), 0), in_skin(model.nodes.size(), 0);
        for (int s : ch.skins)
            for (int j : model.skins[std::size_t(s)].joints) {
                in_skin[std::size_t(j)] = 1;
                for (int a = j; a != -1 && !in[std::size_t(a)]; a = doc.parent[std::size_t(a)])
                    in[std::size_t(a)] = 1;
            }
        for (int n : order)
            if (in[std::size_t(n)]) ch.joints.push_back(n);
        // Our placement node: the single top node, no joint of any skin, marked in its extras.
        Transform placement;
        const int top = ch.joints.front();
        const bool single_root = std::count_if(ch.joints.begin(), ch.joints.end(),
                                               [&](int n) { return doc.parent[std::size_t(n)] == -1; }) == 1;
        if (single_root && !in_skin[std::size_t(top)] && ch.joints.size() > 1 &&
            is_placement_node(model.nodes[std::size_t(top)])) {
            ch.placement_node = top;
            placement = node_transform(model.nodes[std::size_t(top)], file, node_label(model, std::size_t(top)));
            ch.joints.erase(ch.joints.begin());
        }
        std::map<int, std::size_t> index;
        Skeleton skeleton;
        std::vector<char> has_ibm;
        for (int n : ch.joints) {
            Joint joint;
            joint.name = doc.node_names[std::size_t(n)];
            const int p = doc.parent[std::size_t(n)];
            joint.parent = p == -1 || p == ch.placement_node ? -1 : int(index.at(p));
            joint.rest = node_transform(model.nodes[std::size_t(n)], file, node_label(model, std::size_t(n)));
            index[n] = skeleton.joints.size();
            skeleton.joints.push_back(joint);
            has_ibm.push_back(0);
        }
        const std::vector<glm::dmat4> world = forward_kinematics(skeleton, rest_pose(skeleton));
        for (int s : ch.skins) {
            const tinygltf::Skin& skin = model.skins[std::size_t(s)];
            const std::string where =
                "skin " + std::to_string(s) + (skin.name.empty() ? "" : " (" + in_quotes(skin.name) + ")");
            if (skin.inverseBindMatrices < 0) {
                if (!options.allow_missing_inverse_bind_matrices)
                    fail(
                        file, where,
                        "has no inverseBindMatrices (glTF implies identity, which is almost always an authoring error; "
                        "allow_missing_inverse_bind_matrices accepts it)");
                out.warnings.push_back(file + ": " + where + ": no inverseBindMatrices, identity used");
                for (int j : skin.joints) {
                    const std::size_t k = index.at(j);
                    if (!has_ibm[k]) skeleton.joints[k].inverse_bind = glm::dmat4(1.0);
                    has_ibm[k] = 1;
                }
                continue;
            }
            const gltf::AccessorData& ibm = accessor(skin.inverseBindMatrices, where + ", inverseBindMatrices");
            const tinygltf::Accessor& a = model.accessors[std::size_t(skin.inverseBindMatrices)];
            if (a.type != TINYGLTF_TYPE_MAT4 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
                fail(file, where + ", inverseBindMatrices", "must be a MAT4 FLOAT accessor");
            if (ibm.count < skin.joints.size())
                fail(file, where + ", inverseBindMatrices",
                     std::to_string(ibm.count) + " matrices for " + std::to_string(skin.joints.size()) + " joints");
            if (!finite(ibm.values)) fail(file, where + ", inverseBindMatrices", "not finite");
            std::size_t differing = 0;
            for (std::size_t i = 0; i < skin.joints.size(); ++i) {
                const std::size_t k = index.at(skin.joints[i]);
                const glm::dmat4 m = to_dmat4(ibm.values, i * 16);
                if (!has_ibm[k]) {
                    skeleton.joints[k].inverse_bind = m;
                    has_ibm[k] = 1;
                    continue;
                }
                double diff = 0.0;
                for (int c = 0; c < 4; ++c)
                    for (int r = 0; r < 4; ++r)
                        diff = std::max(diff, std::abs(m[c][r] - skeleton.joints[k].inverse_bind[c][r]));
                if (diff > 1e-4) ++differing;
            }
            // Legitimate (each skin binds its own mesh, FBX2glTF bakes the mesh transform in), and
            // carried unchanged on write; only the Skeleton can hold one matrix per joint.
            if (differing > 0)
                out.warnings.push_back(file + ": " + where + ": " + std::to_string(differing) +
                                       " joints have other inverse bind matrices than in an earlier skin of the "
                                       "character; the skeleton keeps the first");
        }
        for (std::size_t k = 0; k < skeleton.joints.size(); ++k)
            if (!has_ibm[k]) skeleton.joints[k].inverse_bind = glm::inverse(world[k]);
        try {
            skeleton.validate();
        } catch (const Error& e) {
            throw Error(Location{file, {}, {}, e.location().where}, e.message());
        }
        skeletons.push_back(std::move(skeleton));
        placements.push_back(placement);
    }

    void name_characters() {
        const tinygltf::Model& model = doc.model;
        const std::string stem = file_stem(file);
        std::set<std::string> taken;
        for (std::size_t c = 0; c < doc.characters.size(); ++c) {
            Impl::Character& ch = doc.characters[c];
            std::string name;
            if (ch.placement_node >= 0)
                name = doc.node_names[std::size_t(ch.placement_node)];
            else if (doc.characters.size() == 1)
                name = stem;
            else if (!model.skins[std::size_t(ch.skins.front())].name.empty())
                name = model.skins[std::size_t(ch.skins.front())].name;
            else
                name = stem + "_" + std::to_string(c + 1);
            ch.name = unique_name(name, taken);
            skeletons[c].name = ch.name;
        }
    }

    // Which character carries each node (skeleton, skinned mesh nodes, descendants of joints), for
    // weights channels and warnings; -1 for none.
    std::vector<int> carriers() const {
        const tinygltf::Model& model = doc.model;
        std::vector<int> carrier(model.nodes.size(), -1);
        std::set<int> joints;
        for (const Impl::Character& ch : doc.characters)
            joints.insert(ch.joints.begin(), ch.joints.end());
        for (std::size_t c = 0; c < doc.characters.size(); ++c) {
            const Impl::Character& ch = doc.characters[c];
            std::vector<int> stack(ch.joints.begin(), ch.joints.end());
            stack.insert(stack.end(), ch.skinned_nodes.begin(), ch.skinned_nodes.end());
            while (!stack.empty()) {
                const int n = stack.back();
                stack.pop_back();
                if (carrier[std::size_t(n)] != -1) continue;
                carrier[std::size_t(n)] = int(c);
                // Attachments: not another character's joints or skinned meshes (a shared ancestor
                // has the other armature below it).
                for (int child : model.nodes[std::size_t(n)].children)
                    if (!joints.count(child) && model.nodes[std::size_t(child)].skin < 0) stack.push_back(child);
            }
        }
        return carrier;
    }

    static std::size_t morph_targets(const tinygltf::Model& model, const tinygltf::Node& node) {
        if (node.mesh < 0 || model.meshes[std::size_t(node.mesh)].primitives.empty()) return 0;
        return model.meshes[std::size_t(node.mesh)].primitives.front().targets.size();
    }

    void read_animations() {
        const tinygltf::Model& model = doc.model;
        const std::vector<int> carrier = carriers();
        std::vector<std::map<int, std::size_t>> joint_of(doc.characters.size());
        for (std::size_t c = 0; c < doc.characters.size(); ++c)
            for (std::size_t k = 0; k < doc.characters[c].joints.size(); ++k)
                joint_of[c][doc.characters[c].joints[k]] = k;
        std::vector<std::set<std::string>> clip_names(doc.characters.size());

        for (std::size_t ai = 0; ai < model.animations.size(); ++ai) {
            const tinygltf::Animation& anim = model.animations[ai];
            const std::string name = anim.name.empty() ? "animation_" + std::to_string(ai) : anim.name;
            std::vector<RawClip> clips(doc.characters.size());
            std::vector<std::map<std::size_t, std::size_t>> track_of(doc.characters.size());
            std::set<std::pair<int, std::string>> seen;
            std::set<int> ignored_nodes;
            for (std::size_t ci = 0; ci < anim.channels.size(); ++ci) {
                const tinygltf::AnimationChannel& ch = anim.channels[ci];
                const std::string where = "animation " + in_quotes(name) + ", channel " + std::to_string(ci);
                if (ch.target_node < 0) {
                    out.warnings.push_back(file + ": " + where + ": no target node; ignored");
                    continue;
                }
                if (!valid_index(ch.target_node, model.nodes))
                    fail(file, where, "target node " + std::to_string(ch.target_node) + " does not exist");
                if (!valid_index(ch.sampler, anim.samplers))
                    fail(file, where, "sampler " + std::to_string(ch.sampler) + " does not exist");
                const std::string& path = ch.target_path;
                if (path != "translation" && path != "rotation" && path != "scale" && path != "weights") {
                    out.warnings.push_back(file + ": " + where + ": path " + in_quotes(path) +
                                           " not supported; ignored");
                    continue;
                }
                if (!seen.emplace(ch.target_node, path).second) {
                    out.warnings.push_back(file + ": " + where + ": a second channel for " +
                                           node_label(model, std::size_t(ch.target_node)) + " " + path + "; ignored");
                    continue;
                }
                std::vector<std::size_t> targets;
                if (path == "weights") {
                    if (carrier[std::size_t(ch.target_node)] >= 0)
                        targets.push_back(std::size_t(carrier[std::size_t(ch.target_node)]));
                } else {
                    for (std::size_t c = 0; c < doc.characters.size(); ++c)
                        if (joint_of[c].count(ch.target_node)) targets.push_back(c);
                }
                if (targets.empty()) {
                    if (ignored_nodes.insert(ch.target_node).second)
                        out.warnings.push_back(file + ": animation " + in_quotes(name) + ": " +
                                               node_label(model, std::size_t(ch.target_node)) +
                                               " belongs to no character; its channels are ignored");
                    continue;
                }
                read_channel(anim, ch, where, targets, joint_of, clips, track_of);
            }
            for (std::size_t c = 0; c < doc.characters.size(); ++c) {
                RawClip& clip = clips[c];
                if (clip.tracks.empty() && clip.weights.empty()) continue;
                clip.name = unique_name(name, clip_names[c]);
                try {
                    clip.validate(skeletons[c]);
                } catch (const Error& e) {
                    throw Error(Location{file, {}, {}, e.location().where}, e.message());
                }
                out.characters[c].clips.push_back(std::move(clip));
            }
        }
    }

    static Interpolation interpolation(const std::string& s, const std::string& file, const std::string& where) {
        if (s == "LINEAR" || s.empty()) return Interpolation::linear;
        if (s == "STEP") return Interpolation::step;
        if (s == "CUBICSPLINE") return Interpolation::cubic_spline;
        fail(file, where, "unknown interpolation " + in_quotes(s));
    }

    void read_channel(const tinygltf::Animation& anim, const tinygltf::AnimationChannel& ch, const std::string& where,
                      const std::vector<std::size_t>& targets, const std::vector<std::map<int, std::size_t>>& joint_of,
                      std::vector<RawClip>& clips, std::vector<std::map<std::size_t, std::size_t>>& track_of) {
        const tinygltf::Model& model = doc.model;
        const tinygltf::AnimationSampler& sampler = anim.samplers[std::size_t(ch.sampler)];
        const Interpolation interp = interpolation(sampler.interpolation, file, where);
        const std::size_t per_key = interp == Interpolation::cubic_spline ? 3 : 1;
        const gltf::AccessorData& input = accessor(sampler.input, where + ", sampler input");
        const tinygltf::Accessor& in_acc = model.accessors[std::size_t(sampler.input)];
        if (in_acc.type != TINYGLTF_TYPE_SCALAR || in_acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail(file, where + ", sampler input", "must be a SCALAR FLOAT accessor");
        const gltf::AccessorData& output = accessor(sampler.output, where + ", sampler output");
        const tinygltf::Accessor& out_acc = model.accessors[std::size_t(sampler.output)];
        const int ct = out_acc.componentType;
        const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
        const bool is_normalized_int = out_acc.normalized && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && !is_float;
        const std::string& path = ch.target_path;
        const std::string out_where = where + ", sampler output";
        if (path == "weights") {
            if (out_acc.type != TINYGLTF_TYPE_SCALAR || !(is_float || is_normalized_int))
                fail(file, out_where, "weights must be SCALAR FLOAT or normalized integers");
        } else if (path == "rotation") {
            if (out_acc.type != TINYGLTF_TYPE_VEC4 || !(is_float || is_normalized_int))
                fail(file, out_where, "rotations must be VEC4 FLOAT or normalized integers");
        } else if (out_acc.type != TINYGLTF_TYPE_VEC3 || !is_float) {
            fail(file, out_where, path + " must be a VEC3 FLOAT accessor");
        }
        std::vector<double> times(input.values.begin(), input.values.end());
        const std::size_t keys = times.size();
        std::size_t per_value = output.components;
        std::size_t target_count = 1;
        if (path == "weights") {
            const tinygltf::Node& node = model.nodes[std::size_t(ch.target_node)];
            target_count = morph_targets(model, node);
            if (target_count == 0) {
                if (output.count % (keys * per_key) != 0)
                    fail(file, out_where,
                         std::to_string(output.count) + " weights do not divide into " + std::to_string(keys) +
                             " keys");
                target_count = output.count / (keys * per_key);
            }
            per_value = target_count;
        }
        const std::size_t expected = keys * per_key * (path == "weights" ? target_count : 1);
        if (output.count != expected)
            fail(file, out_where,
                 std::to_string(output.count) + " values for " + std::to_string(keys) + " keys (expected " +
                     std::to_string(expected) + ")");
        (void)per_value;
        for (std::size_t c : targets) {
            RawClip& clip = clips[c];
            if (path == "weights") {
                RawWeightsTrack w;
                w.node = doc.node_names[std::size_t(ch.target_node)];
                w.target_count = target_count;
                w.interpolation = interp;
                w.times = times;
                w.values = output.values;
                clip.weights.push_back(std::move(w));
                continue;
            }
            const std::size_t joint = joint_of[c].at(ch.target_node);
            auto [it, fresh] = track_of[c].emplace(joint, clip.tracks.size());
            if (fresh) {
                clip.tracks.emplace_back();
                clip.tracks.back().joint = joint;
            }
            RawJointTrack& track = clip.tracks[it->second];
            const std::vector<double>& v = output.values;
            if (path == "rotation") {
                track.rotation.interpolation = interp;
                track.rotation.times = times;
                track.rotation.values.resize(output.count);
                for (std::size_t i = 0; i < output.count; ++i)
                    track.rotation.values[i] = glm::dquat(v[4 * i + 3], v[4 * i], v[4 * i + 1], v[4 * i + 2]);
            } else {
                KeyChannel<glm::dvec3>& channel = path == "translation" ? track.translation : track.scale;
                channel.interpolation = interp;
                channel.times = times;
                channel.values.resize(output.count);
                for (std::size_t i = 0; i < output.count; ++i)
                    channel.values[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
            }
        }
    }

    void warn_uncarried() {
        const tinygltf::Model& model = doc.model;
        const std::vector<int> carrier = carriers();
        for (std::size_t n = 0; n < model.nodes.size(); ++n)
            if (carrier[n] == -1 && model.nodes[n].mesh >= 0)
                out.warnings.push_back(file + ": " + node_label(model, n) +
                                       " has a mesh but belongs to no character; it is not carried into written files");
        if (doc.characters.empty()) out.warnings.push_back(file + ": no skins, so no characters");
    }
};

} // namespace

GltfFile parse_gltf(std::string_view bytes, const std::string& source, const GltfReadOptions& options) {
    auto impl = std::make_unique<Impl>();
    impl->file = source;
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        throw Error(Location{source, {}, {}, {}}, "too large for a glTF file (4 GiB at most)");
    const bool binary = bytes.size() >= 4 && le32(bytes, 0) == glb_magic;
    if (!binary && bytes.size() >= 4 && bytes.substr(0, 3) == "glT")
        throw Error(Location{source, {}, {}, "GLB header"}, "truncated or corrupt GLB magic");
    if (bytes.empty()) throw Error(Location{source, {}, {}, {}}, "empty file");
    std::string_view json = binary ? check_glb(bytes, source) : bytes;
    gltf::precheck_json(json, source, binary ? "JSON chunk" : "");

    gltf::FsContext context{options.base_dir};
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks(gltf::file_callbacks(context));
    loader.SetImageLoader(&keep_encoded_image, nullptr);
    std::string err, warn;
    bool ok = false;
    try {
        const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
        ok = binary ? loader.LoadBinaryFromMemory(&impl->model, &err, &warn, data, unsigned(bytes.size()),
                                                  options.base_dir)
                    : loader.LoadASCIIFromString(&impl->model, &err, &warn, bytes.data(), unsigned(bytes.size()),
                                                 options.base_dir);
    } catch (const std::exception& e) {
        throw Error(Location{source, {}, {}, {}}, std::string("cannot load glTF: ") + e.what());
    }
    // tinygltf reports a skin without inverseBindMatrices as an error but loads it; we decide below.
    std::string kept;
    std::istringstream lines(err);
    for (std::string line; std::getline(lines, line);)
        if (line.find("'inverseBindMatrices' property is missing") == std::string::npos) kept += line + "\n";
    err = kept;
    if (!ok || !err.empty()) {
        std::string message = "cannot load glTF: " + one_line(err.empty() ? std::string("unknown error") : err);
        if (options.base_dir.empty() && message.find("File not found") != std::string::npos)
            message += " (external resources are not allowed when reading from memory)";
        throw Error(Location{source, {}, {}, {}}, message);
    }
    check_structure(impl->model, source);
    impl->parent = parents(impl->model, source);

    GltfFile result;
    result.file = source;
    if (!warn.empty()) result.warnings.push_back(source + ": " + one_line(warn));
    Reader reader{source, options, *impl, result, {}, {}, {}};
    reader.build_characters();
    for (std::size_t c = 0; c < impl->characters.size(); ++c) {
        GltfCharacter ch;
        ch.name = impl->characters[c].name;
        ch.skeleton = reader.skeletons[c];
        ch.placement = reader.placements[c];
        ch.document_character = c;
        result.characters.push_back(std::move(ch));
    }
    reader.read_animations();
    reader.warn_uncarried();
    const std::shared_ptr<const GltfDocument> document = std::make_shared<const GltfDocument>(std::move(impl));
    for (GltfCharacter& ch : result.characters)
        ch.document = document;
    return result;
}

GltfFile read_gltf(const std::string& path, const GltfReadOptions& options) {
    const std::string bytes = read_text(path);
    GltfReadOptions resolved = options;
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    resolved.base_dir = folder.empty() ? std::string(".") : folder.string();
    return parse_gltf(bytes, path, resolved);
}

} // namespace smd::animation
