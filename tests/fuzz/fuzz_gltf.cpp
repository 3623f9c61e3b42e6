// libFuzzer target for the glTF reader (gltf.hpp, DESIGN §7): on any bytes, parse_gltf either
// returns or throws smd::Error; anything else escaping, or a sanitizer report, is a bug. What it
// accepts must survive the writer: every character with its clips (sampled at 10 Hz, short clips
// only, to bound the work) is written to a .glb, which must read back with the same characters.
// External resources are refused (no base_dir), so the fuzzer never touches the file system.
// Seeds: tests/fuzz/corpus/gltf (the arm of tests/data/gltf).
#include <smd/animation/gltf.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

using namespace smd::animation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    GltfFile file;
    try {
        file = parse_gltf(bytes, "fuzz.glb");
    } catch (const smd::Error&) {
        return 0;
    }
    GltfOutput output;
    for (const GltfCharacter& character : file.characters) {
        if (character.skeleton.size() > 256) return 0;
        GltfOutputCharacter out = output_character(character);
        for (const RawClip& raw : character.clips) {
            if (!(raw.duration() <= 5.0)) continue;
            out.animations.push_back({build_clip(raw, character.skeleton, 10.0), ""});
        }
        output.characters.push_back(std::move(out));
    }
    std::string glb;
    try {
        glb = format_glb(output);
    } catch (const smd::Error&) {
        // Accepted input whose meshes cannot be carried (e.g. morph weights on a node of no
        // character) may be refused by the writer, with a located error: fine.
        return 0;
    }
    const GltfFile again = parse_gltf(glb, "fuzz-again.glb");
    if (again.characters.size() != file.characters.size()) std::abort();
    for (std::size_t c = 0; c < again.characters.size(); ++c)
        if (again.characters[c].skeleton.size() != file.characters[c].skeleton.size()) std::abort();
    return 0;
}
