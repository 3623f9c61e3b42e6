// smd-extract: a joint's global trajectory in an animation, as a take (smd-take/1) — a mocap hand
// studied as a doodle (thesis Fig. 5.16): recognize it, measure its Laban features, compare it.
#include "tool_support.hpp"

#include <smd/animation/character_file.hpp>
#include <smd/io.hpp>

#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"Write one joint's world trajectory in an animation (glTF or BVH) as a take.\n"
                 "Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-extract"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string input, animation, joint, character, output = "-";
    double fps = 0.0;
    app.add_option("INPUT", input, "animated character: .glb, .gltf or .bvh")->required();
    app.add_option("-a,--animation", animation, "animation to sample (default: the first)");
    app.add_option("-j,--joint", joint, "joint whose trajectory to write")->required();
    app.add_option("--character", character, "glTF character to use (default: the first)");
    app.add_option("--fps", fps, "sampling rate (default: the BVH's own, 30 for glTF)")->check(CLI::PositiveNumber);
    app.add_option("-o,--output", output, "take to write; - is standard output")->capture_default_str();

    return smd::tools::run(app, argc, argv, [&] {
        const auto file = smd::animation::read_character_file(input, character);
        if (file.clips.empty()) throw smd::Error(smd::Location{file.file, {}, {}, {}}, "has no animation");
        const auto& raw = animation.empty() ? file.clips.front() : smd::animation::find_clip(file, animation);
        const std::size_t j = smd::animation::find_joint(file, joint);
        const auto clip = smd::tools::within_file(file.file, [&] {
            return smd::animation::build_clip(raw, file.skeleton, fps > 0.0 ? fps : file.native_rate_hz);
        });
        smd::write_take(smd::animation::joint_take(file, clip, j), output);
        return smd::tools::kExitOk;
    });
}
