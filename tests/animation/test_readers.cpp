// Bad input to the animation layer's JSON readers (smd-rig/1, smd-keyframes/1, smd-stages/1,
// smd-partition/1, the glTF JSON check and the extras a writer is given): every class of bad input
// — a number that overflows (1e999), a value of the wrong type, a text cut short, nesting 100000
// levels deep, counts beyond the documented limits — ends in an smd::Error that names the file and
// the line and column of the value, without a crash.

#include <smd/animation/gltf.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/rig.hpp>
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>

#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

using namespace smd::animation;

using smd::test::check_error_at;
using smd::test::error_from;
using smd::test::replaced;
using smd::test::too_deep_at;

namespace {





std::string nested(const std::string& prefix, std::size_t levels) { return prefix + std::string(levels, '['); }


const std::string kRig = "{\"format\": \"smd-rig/1\",\n"
                         " \"joints\": [{\"name\": \"Hips\", \"translation\": [0, 1, 0]},\n"
                         "            {\"name\": \"Spine\", \"parent\": \"Hips\", \"translation\": [0, 0.1, 0]}]}";

const std::string kStages = "{\"format\": \"smd-stages/1\", \"clips\": [\n"
                            "  {\"clip\": \"Punch\", \"preparation\": 0.1, \"anticipation\": 0.35, \"execution\": 0.5,\n"
                            "   \"follow_through\": 0.8, \"transition\": 1.0}]}";

const std::string kGltf = "{\"asset\": {\"version\": \"2.0\"},\n \"scenes\": [{\"nodes\": []}]}";


Skeleton two_joints() { return parse_rig(kRig, "ok.rig.json").skeleton; }

std::string clip_text(const std::string& keys, const std::string& duration = "1.0") {
    return "{\"format\": \"smd-keyframes/1\", \"name\": \"T\", \"duration\": " + duration +
           ",\n \"stages\": {\"preparation\": 0.1, \"anticipation\": 0.2, \"execution\": 0.5, \"follow_through\": "
           "0.8, \"transition\": " +
           duration + "},\n \"keys\": " + keys + "}";
}

} // namespace

TEST_CASE("smd-rig/1: bad input is located at the value", "[readers]") {
    REQUIRE_NOTHROW(parse_rig(kRig, "ok.rig.json"));
    const std::string file = "bad.rig.json";
    const auto rig_error = [&](const std::string& text) { return error_from([&] { parse_rig(text, file); }); };

    const std::string overflow = replaced(kRig, "[0, 0.1, 0]", "[0, 1e999, 0]");
    smd::Error e = rig_error(overflow);
    check_error_at(e, file, overflow, overflow.find("1e999"));
    CHECK_THAT(e.message(), Catch::Contains("non-finite number"));

    const std::string wrong = replaced(kRig, "[0, 0.1, 0]", "\"up\"");
    e = rig_error(wrong);
    check_error_at(e, file, wrong, wrong.find("\"up\""));
    CHECK_THAT(e.what(), Catch::Contains("joint 1 'Spine'") && Catch::Contains("expected [x, y, z]"));

    const std::string parent = replaced(kRig, "\"parent\": \"Hips\"", "\"parent\": \"Chest\"");
    check_error_at(rig_error(parent), file, parent, parent.find("\"Chest\""));

    const std::string cut = kRig.substr(0, kRig.find("{\"name\": \"Spine\""));
    e = rig_error(cut);
    check_error_at(e, file, cut, cut.size());
    CHECK_THAT(e.message(), Catch::Contains("syntax error"));

    const std::string deep = nested("{\"format\": \"smd-rig/1\", \"joints\": ", 100000);
    e = rig_error(deep);
    check_error_at(e, file, deep, too_deep_at(deep, 128));
    CHECK_THAT(e.message(), Catch::Contains("nesting deeper than"));

    // More joints than kMaxRigJoints: refused at the array, before any joint is built.
    std::string many = "{\"format\": \"smd-rig/1\", \"joints\": [";
    for (std::size_t j = 0; j <= kMaxRigJoints; ++j)
        many += (j ? ",{\"name\":\"j" : "{\"name\":\"j") + std::to_string(j) + "\",\"translation\":[0,0,0]}";
    many += "]}";
    e = rig_error(many);
    check_error_at(e, file, many, many.find('['));
    CHECK_THAT(e.message(), Catch::Contains(std::to_string(kMaxRigJoints + 1) + " entries") &&
                                Catch::Contains(std::to_string(kMaxRigJoints) + " allowed"));
}

TEST_CASE("smd-keyframes/1: bad input is located at the value", "[readers]") {
    const Skeleton sk = two_joints();
    const std::string good_keys = "[{\"t\": 0, \"rotations\": {\"Spine\": [10, 0, 0]}}, {\"t\": 1.0}]";
    REQUIRE_NOTHROW(parse_keyframe_clip(clip_text(good_keys), "ok.clip.json", sk));
    const std::string file = "bad.clip.json";
    const auto clip_error = [&](const std::string& text) {
        return error_from([&] { parse_keyframe_clip(text, file, sk); });
    };

    const std::string overflow = clip_text("[{\"t\": 0, \"rotations\": {\"Spine\": [10, -1e999, 0]}}, {\"t\": 1.0}]");
    check_error_at(clip_error(overflow), file, overflow, overflow.find("-1e999"));

    const std::string wrong = clip_text("[{\"t\": 0}, {\"t\": \"end\"}]");
    smd::Error e = clip_error(wrong);
    check_error_at(e, file, wrong, wrong.find("\"end\""));
    CHECK_THAT(e.what(), Catch::Contains("key 1") && Catch::Contains("expected a number"));

    const std::string order = clip_text("[{\"t\": 0}, {\"t\": 0.6}, {\"t\": 0.4}, {\"t\": 1.0}]");
    check_error_at(clip_error(order), file, order, order.find("0.4}"));

    // Inside an object that more members follow ("stages" before "keys"): still at the value.
    const std::string stage = replaced(clip_text(good_keys), "\"anticipation\": 0.2", "\"anticipation\": 0.05");
    e = clip_error(stage);
    check_error_at(e, file, stage, stage.find("0.05"));
    CHECK_THAT(e.what(), Catch::Contains("stage \"anticipation\"") && Catch::Contains("comes before"));

    const std::string full = clip_text(good_keys);
    const std::string cut = full.substr(0, full.find("\"keys\"") + 9);
    check_error_at(clip_error(cut), file, cut, cut.size());

    const std::string deep = nested("{\"format\": \"smd-keyframes/1\", \"keys\": ", 100000);
    check_error_at(clip_error(deep), file, deep, too_deep_at(deep, 128));

    // A long clip would be sampled frame by frame: refused at its duration.
    const std::string long_clip = clip_text("[{\"t\": 0}, {\"t\": 1e9}]", "1e9");
    e = clip_error(long_clip);
    check_error_at(e, file, long_clip, long_clip.find("1e9"));
    CHECK_THAT(e.message(), Catch::Contains("60 s"));

    std::string keys = "[";
    for (std::size_t k = 0; k <= kMaxClipKeys; ++k)
        keys += (k ? ", {\"t\": " : "{\"t\": ") + std::to_string(static_cast<double>(k) / kMaxClipKeys) + "}";
    keys += "]";
    const std::string many = clip_text(keys);
    e = clip_error(many);
    check_error_at(e, file, many, many.find("[{\"t\""));
    CHECK_THAT(e.message(), Catch::Contains(std::to_string(kMaxClipKeys) + " allowed"));
}

TEST_CASE("smd-stages/1: bad input is located at the value", "[readers]") {
    REQUIRE_NOTHROW(parse_stages(kStages, "ok.stages.json"));
    const std::string file = "bad.stages.json";
    const auto stages_error = [&](const std::string& text) {
        return error_from([&] { (void)parse_stages(text, file); });
    };

    const std::string overflow = replaced(kStages, "\"execution\": 0.5", "\"execution\": 1e999");
    smd::Error e = stages_error(overflow);
    check_error_at(e, file, overflow, overflow.find("1e999"));
    CHECK_THAT(e.message(), Catch::Contains("non-finite number"));

    const std::string wrong = replaced(kStages, "\"execution\": 0.5", "\"execution\": [0.5]");
    e = stages_error(wrong);
    check_error_at(e, file, wrong, wrong.find("[0.5]"));
    CHECK_THAT(e.what(), Catch::Contains("clip 'Punch'") && Catch::Contains("expected a number"));

    // Out of order: at the stage whose end comes too early.
    const std::string order = replaced(kStages, "\"execution\": 0.5", "\"execution\": 0.3");
    e = stages_error(order);
    check_error_at(e, file, order, order.find("0.3,"));
    CHECK_THAT(e.what(), Catch::Contains("\"execution\"") && Catch::Contains("before the end of"));

    const std::string unknown = replaced(kStages, "\"transition\": 1.0", "\"transition\": 1.0, \"trasition\": 2");
    check_error_at(stages_error(unknown), file, unknown, unknown.find("2}"));

    const std::string cut = kStages.substr(0, kStages.find("\"follow_through\"") + 17);
    check_error_at(stages_error(cut), file, cut, cut.size());

    const std::string deep = nested("{\"format\": \"smd-stages/1\", \"clips\": ", 100000);
    check_error_at(stages_error(deep), file, deep, too_deep_at(deep, 128));
}

TEST_CASE("smd-partition/1: bad input is located at the value", "[readers]") {
    const std::string good = "{\"format\": \"smd-partition/1\",\n \"pelvis\": \"Hips\", \"head\": \"Head\"}";
    REQUIRE_NOTHROW(parse_partition_override(good, "ok.json"));
    const std::string file = "bad.partition.json";
    const auto partition_error = [&](const std::string& text) {
        return error_from([&] { (void)parse_partition_override(text, file); });
    };

    const std::string overflow = replaced(good, "\"Head\"", "1e999");
    check_error_at(partition_error(overflow), file, overflow, overflow.find("1e999"));

    const std::string wrong = replaced(good, "\"Head\"", "3");
    smd::Error e = partition_error(wrong);
    check_error_at(e, file, wrong, wrong.find('3'));
    CHECK_THAT(e.what(), Catch::Contains("head") && Catch::Contains("non-empty joint name"));

    const std::string list = replaced(good, "\"pelvis\": \"Hips\", \"head\": \"Head\"", "\"spine\": [\"Hips\", 7]");
    e = partition_error(list);
    check_error_at(e, file, list, list.find('7'));
    CHECK_THAT(e.what(), Catch::Contains("spine[1]"));

    const std::string unknown = replaced(good, "\"head\"", "\"heda\"");
    check_error_at(partition_error(unknown), file, unknown, unknown.find("\"Head\""));

    const std::string cut = good.substr(0, good.find("\"Hips\""));
    check_error_at(partition_error(cut), file, cut, cut.size());

    const std::string deep = nested("{\"pelvis\": ", 100000);
    check_error_at(partition_error(deep), file, deep, too_deep_at(deep, 128));
}

TEST_CASE("glTF JSON and extras: bad input is located at the value", "[readers]") {
    const std::string file = "bad.gltf";
    const auto gltf_error = [&](const std::string& text) { return error_from([&] { (void)parse_gltf(text, file); }); };

    const std::string overflow = replaced(kGltf, "[]", "[1e999]");
    smd::Error e = gltf_error(overflow);
    check_error_at(e, file, overflow, overflow.find("1e999"));
    CHECK_THAT(e.message(), Catch::Contains("not valid JSON") && Catch::Contains("non-finite number"));

    const std::string version = replaced(kGltf, "\"2.0\"", "\"1.0\"");
    e = gltf_error(version);
    check_error_at(e, file, version, version.find("\"1.0\""));
    CHECK_THAT(e.what(), Catch::Contains("asset.version") && Catch::Contains("only 2.x"));

    const std::string wrong = replaced(kGltf, "\"scenes\"", "\"extensionsRequired\": [3], \"scenes\"");
    e = gltf_error(wrong);
    check_error_at(e, file, wrong, wrong.find("3]"));
    CHECK_THAT(e.what(), Catch::Contains("extensionsRequired") && Catch::Contains("not a string"));

    const std::string uri = replaced(kGltf, "\"scenes\"", "\"buffers\": [{\"uri\": \"../x.bin\", \"byteLength\": 4}], \"scenes\"");
    check_error_at(gltf_error(uri), file, uri, uri.find("\"../x.bin\""));

    const std::string cut = kGltf.substr(0, kGltf.find("[{"));
    check_error_at(gltf_error(cut), file, cut, cut.size());

    const std::string deep = nested("{\"asset\": {\"version\": \"2.0\"}, \"extras\": ", 100000);
    e = gltf_error(deep);
    check_error_at(e, file, deep, too_deep_at(deep, 128));
    CHECK_THAT(e.message(), Catch::Contains("nesting deeper than"));

    // A .gltf embeds its buffers as strings: one longer than the layer's default string limit is fine.
    const std::string big = replaced(kGltf, "\"scenes\"", "\"extras\": {\"blob\": \"" + std::string(std::size_t{17} << 20, 'A') + "\"}, \"scenes\"");
    CHECK_NOTHROW(parse_gltf(big, "big.gltf"));
}

TEST_CASE("glTF writer: extras that are not JSON name the line and column inside them", "[readers]") {
    GltfOutput output;
    output.scene_extras_json = "{\"take\": \"t.smd.json\",\n \"n\": 1e999}";
    const std::string message = error_from([&] { write_glb(output, "unused.glb"); }).what();
    CHECK_THAT(message, Catch::Contains("extras are not valid JSON") && Catch::Contains("line 2, column 7") &&
                            Catch::Contains("non-finite number"));
}
