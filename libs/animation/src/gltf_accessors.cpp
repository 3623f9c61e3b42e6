// gltf::read_accessor and gltf::check_accessor (gltf_internal.hpp): a glTF accessor's elements
// (glTF 2.0 §3.6.2: strided buffer views, normalized integers, sparse substitutions) decoded to
// doubles, every index, offset and size checked first because tinygltf trusts them.
#include "gltf_internal.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace smd::animation::gltf {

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

// One component of type T; normalized integers divided by their largest value (signed ones
// clamped at -1, as the spec says), floats as they are.
template <class T>
double decode_as(const unsigned char* p, bool normalized) {
    T v{};
    std::memcpy(&v, p, sizeof v);
    if constexpr (std::is_floating_point_v<T>) {
        return double(v);
    } else {
        constexpr double largest = double(std::numeric_limits<T>::max());
        if (!normalized) return double(v);
        if constexpr (std::is_signed_v<T>) return std::max(double(v) / largest, -1.0);
        return double(v) / largest;
    }
}

double decode_component(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return decode_as<std::int8_t>(p, normalized);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return decode_as<std::uint8_t>(p, normalized);
    case TINYGLTF_COMPONENT_TYPE_SHORT: return decode_as<std::int16_t>(p, normalized);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return decode_as<std::uint16_t>(p, normalized);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return decode_as<std::uint32_t>(p, normalized);
    default: return decode_as<float>(p, normalized);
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

} // namespace smd::animation::gltf
