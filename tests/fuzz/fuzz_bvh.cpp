// libFuzzer target for the BVH reader (bvh.hpp, DESIGN §7): on any input, parse_bvh either returns or
// throws smd::Error; anything else escaping, or a sanitizer report, is a bug. What it accepts must
// survive the writer: exporting it with its own layout and scale and reading that back gives the
// same joints, the same frame count and the same local transforms (rotations to 1e-6 rad,
// translations to a relative 1e-9) — the writer may not fail on, nor change, an accepted document.
#include <smd/animation/bvh.hpp>
#include <smd/error.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

using namespace smd::animation;

void check(bool condition) {
    if (!condition) std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    BvhDocument first;
    try {
        first = parse_bvh(text, "fuzz.bvh");
    } catch (const smd::Error&) {
        return 0;
    }
    const Clip clip = to_clip(first);
    BvhDocument second;
    try {
        second =
            parse_bvh(format_bvh(first.skeleton, clip, {first.scale, first.layout}), "fuzz-again.bvh", {first.scale});
    } catch (const smd::Error&) {
        std::abort(); // an accepted document must export and read back
    }
    check(second.skeleton.size() == first.skeleton.size());
    for (std::size_t j = 0; j < first.skeleton.size(); ++j) {
        check(second.skeleton.joints[j].name == first.skeleton.joints[j].name);
        check(second.skeleton.joints[j].parent == first.skeleton.joints[j].parent);
        check(second.layout[j].channels == first.layout[j].channels);
        check(second.layout[j].end_site == first.layout[j].end_site);
    }
    const Clip again = to_clip(second);
    check(again.frame_count() == clip.frame_count());
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        for (std::size_t j = 0; j < clip.joint_count(); ++j) {
            const Transform& a = clip.at(f, j);
            const Transform& b = again.at(f, j);
            const double dot = std::min(1.0, std::abs(glm::dot(a.rotation, b.rotation)));
            check(2.0 * std::acos(dot) <= 1e-6);
            for (int axis = 0; axis < 3; ++axis)
                check(std::abs(a.translation[axis] - b.translation[axis]) <=
                      1e-9 * (1.0 + std::abs(a.translation[axis])));
        }
    return 0;
}
