// libFuzzer target for the smd-rig/1 and smd-keyframes/1 readers (rig.hpp): the input is read as a
// rig, and as a keyframe clip of a fixed two-joint skeleton; each returns or throws smd::Error.
#include <smd/animation/rig.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
const smd::animation::Skeleton& skeleton() {
    static const smd::animation::Skeleton fixed = [] {
        smd::animation::Skeleton s;
        s.name = "fuzz";
        s.joints.push_back(smd::animation::Joint{"root", -1, {}, glm::dmat4(1.0)});
        s.joints.push_back(smd::animation::Joint{"arm", 0, {}, glm::dmat4(1.0)});
        return s;
    }();
    return fixed;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::animation::parse_rig(text, "fuzz");
    } catch (const smd::Error&) {
    }
    try {
        (void)smd::animation::parse_keyframe_clip(text, "fuzz", skeleton());
    } catch (const smd::Error&) {
    }
    return 0;
}
