// glTF reading and writing: the hand-made files of tests/data/gltf (make_test_files.py), every
// shared character (../shared/data/gltf, skipped with a message when absent) round-tripped at 30 Hz
// and at a high rate, generated characters, polylines, several characters in one file, and one test
// per class of bad input. Every written file goes through the Khronos validator
// (tests/js/validate.mjs; scripts/js-deps installs it).

#include <smd/animation/clip.hpp>
#include <smd/animation/gltf.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace smd::animation;
using Catch::Matchers::Contains;
using smd::test::data_path;
using smd::test::error_of;
using smd::test::scratch_dir;
using smd::test::shared_data_path;
using smd::test::slurp;

namespace {

const std::string js_dir = std::string(SMD_TEST_DATA_DIR) + "/../js";

// Runs the Khronos validator on a file: true when it reports no error. Fails the test (with the
// fix) when the validator is not installed.
bool validates(const std::string& file, std::string* report = nullptr) {
    if (!std::filesystem::exists(js_dir + "/node_modules/gltf-validator")) {
        FAIL("the glTF validator is not installed: run scripts/js-deps (npm ci in tests/js)");
    }
    const std::string out = file + ".validator.txt";
    const std::string command =
        "node '" + js_dir + "/validate.mjs' --max-issues 20 '" + file + "' > '" + out + "' 2>&1";
    const int status = std::system(command.c_str());
    const std::string text = slurp(out);
    if (report) *report = text;
    if (status != 0) UNSCOPED_INFO(text);
    return status == 0;
}

bool near(const glm::dvec3& a, const glm::dvec3& b, double tol) {
    const double scale = std::max({1.0, glm::length(a), glm::length(b)});
    return glm::length(a - b) <= tol * scale;
}
bool near(const glm::dquat& a, const glm::dquat& b, double tol) { return std::abs(glm::dot(a, b)) >= 1.0 - tol; }

// Linear/step value of a morph weights track at t (what the writer samples), target_count values.
std::vector<double> weights_at(const RawWeightsTrack& w, double t) {
    const std::size_t n = w.target_count;
    std::vector<double> out(n, 0.0);
    std::size_t k = 0;
    double u = 0.0;
    if (t >= w.times.back()) {
        k = w.times.size() - 1;
    } else if (t > w.times.front()) {
        k = std::size_t(std::upper_bound(w.times.begin(), w.times.end(), t) - w.times.begin()) - 1;
        u = (t - w.times[k]) / (w.times[k + 1] - w.times[k]);
        if (w.interpolation == Interpolation::step) u = 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double a = w.values[k * n + i];
        const double b = u > 0.0 ? w.values[(k + 1) * n + i] : a;
        out[i] = a + (b - a) * u;
    }
    return out;
}

struct Comparison {
    std::size_t frames = 0;
    double worst = 0.0;
};

// The reread raw clip against the source raw clip at the written frame times.
void compare_clips(const RawClip& source, const RawClip& reread, const Skeleton& skeleton, double rate,
                   std::size_t frame_count) {
    std::vector<Transform> a(skeleton.size()), b(skeleton.size());
    for (std::size_t f = 0; f < frame_count; ++f) {
        const double t = double(f) / rate;
        evaluate(source, skeleton, t, a);
        evaluate(reread, skeleton, t, b);
        for (std::size_t j = 0; j < skeleton.size(); ++j) {
            INFO("clip '" << source.name << "', frame " << f << ", joint '" << skeleton.joints[j].name << "'");
            REQUIRE(near(a[j].translation, b[j].translation, 1e-5));
            REQUIRE(near(a[j].rotation, b[j].rotation, 1e-5));
            REQUIRE(near(a[j].scale, b[j].scale, 1e-5));
        }
    }
    // Morph weights, linear or step sources (the written ones are linear at the frame times).
    for (const RawWeightsTrack& w : source.weights) {
        if (w.interpolation == Interpolation::cubic_spline) continue;
        const auto it = std::find_if(reread.weights.begin(), reread.weights.end(),
                                     [&](const RawWeightsTrack& x) { return x.node == w.node; });
        INFO("clip '" << source.name << "', weights of '" << w.node << "'");
        REQUIRE(it != reread.weights.end());
        REQUIRE(it->target_count == w.target_count);
        for (std::size_t f = 0; f < frame_count; ++f) {
            const std::vector<double> x = weights_at(w, double(f) / rate), y = weights_at(*it, double(f) / rate);
            for (std::size_t i = 0; i < x.size(); ++i)
                REQUIRE(std::abs(x[i] - y[i]) < 1e-5);
        }
    }
}

const RawClip* find_clip(const GltfCharacter& character, const std::string& name) {
    for (const RawClip& c : character.clips)
        if (c.name == name) return &c;
    return nullptr;
}

// Read → build_clip at `rate` → write → validate → read back → same joints, clips, poses.
void round_trip(const std::string& path, double rate, const std::string& scratch) {
    const GltfFile source = read_gltf(path);
    REQUIRE(!source.characters.empty());
    for (const GltfCharacter& ch : source.characters) {
        INFO(path << ": character '" << ch.name << "' at " << rate << " Hz");
        GltfOutput output;
        output.characters.push_back(output_character(ch));
        std::vector<Clip> clips;
        for (const RawClip& raw : ch.clips) {
            GltfAnimation a;
            a.clip = build_clip(raw, ch.skeleton, rate);
            a.extras_json = R"({"segments":[{"action":"Walk","t0":0,"t1":0.5}]})";
            clips.push_back(a.clip);
            output.characters.back().animations.push_back(std::move(a));
        }
        const std::string out = scratch + "/" + std::filesystem::path(path).stem().string() + "_" + ch.name + "_" +
                                std::to_string(int(rate)) + ".glb";
        const WriteReport report = write_glb(output, out);
        CHECK(report.bytes == std::filesystem::file_size(out));
        CHECK(validates(out));

        const GltfFile back = read_gltf(out);
        REQUIRE(back.characters.size() == 1);
        const GltfCharacter& again = back.characters.front();
        CHECK(again.name == ch.name);
        REQUIRE(again.skeleton.size() == ch.skeleton.size());
        for (std::size_t j = 0; j < ch.skeleton.size(); ++j) {
            CHECK(again.skeleton.joints[j].name == ch.skeleton.joints[j].name);
            CHECK(again.skeleton.joints[j].parent == ch.skeleton.joints[j].parent);
            CHECK(near(again.skeleton.joints[j].rest.translation, ch.skeleton.joints[j].rest.translation, 1e-6));
            CHECK(near(again.skeleton.joints[j].rest.rotation, ch.skeleton.joints[j].rest.rotation, 1e-9));
        }
        REQUIRE(again.clips.size() == ch.clips.size());
        for (std::size_t k = 0; k < ch.clips.size(); ++k) {
            const RawClip* reread = find_clip(again, ch.clips[k].name);
            INFO("clip '" << ch.clips[k].name << "'");
            REQUIRE(reread != nullptr);
            CHECK(std::abs(reread->duration() - clips[k].duration()) < 1e-6);
            CHECK(std::abs(reread->duration() - ch.clips[k].duration()) < 1e-6);
            compare_clips(ch.clips[k], *reread, ch.skeleton, clips[k].rate_hz, clips[k].frame_count());
        }
        if (path.find("RobotExpressive") != std::string::npos) CHECK(report.repaired_vertices > 0);
    }
}

// A 3-joint chain (hips → spine → head) and a box around the spine.
Skeleton chain_skeleton() {
    Skeleton s;
    s.name = "chain";
    s.joints.push_back({"hips", -1, {}, glm::dmat4(1.0)});
    Joint spine{"spine", 0, {}, glm::dmat4(1.0)};
    spine.rest.translation = {0, 0.5, 0};
    s.joints.push_back(spine);
    Joint head{"head", 1, {}, glm::dmat4(1.0)};
    head.rest.translation = {0, 0.5, 0};
    head.rest.rotation = glm::angleAxis(0.1, glm::dvec3(0, 0, 1));
    s.joints.push_back(head);
    compute_inverse_bind_matrices(s);
    return s;
}

SkinnedMesh box_mesh() {
    SkinnedMesh m;
    m.name = "box";
    m.color = {0.2f, 0.6f, 0.9f, 1.0f};
    for (int i = 0; i < 8; ++i) {
        const float x = (i & 1) ? 0.1f : -0.1f, y = (i & 2) ? 1.0f : 0.0f, z = (i & 4) ? 0.1f : -0.1f;
        m.positions.push_back({x, y, z});
        m.normals.push_back(glm::normalize(glm::vec3(x, y - 0.5f, z)));
        const std::uint16_t j = y > 0.5f ? 2 : 0;
        m.joints.push_back({j, 1, 0, 0});
        m.weights.push_back(i == 0 ? glm::vec4(0.6f, 0.6f, 0.0f, 0.0f) : glm::vec4(0.7f, 0.3f, 0.0f, 0.0f));
    }
    const std::uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : faces)
        m.indices.insert(m.indices.end(), {f[0], f[1], f[2]});
    return m;
}

Clip bend_clip(const Skeleton& s, const std::string& name, double rate = 30.0) {
    RawClip raw;
    raw.name = name;
    RawJointTrack t;
    t.joint = 1;
    t.rotation.times = {0.0, 0.5, 1.0};
    t.rotation.values = {glm::dquat(1, 0, 0, 0), glm::angleAxis(0.8, glm::dvec3(1, 0, 0)), glm::dquat(1, 0, 0, 0)};
    raw.tracks.push_back(t);
    RawJointTrack h;
    h.joint = 0;
    h.translation.times = {0.0, 1.0};
    h.translation.values = {{0, 0, 0}, {0.5, 0, 0.2}};
    raw.tracks.push_back(h);
    return build_clip(raw, s, rate);
}

} // namespace

TEST_CASE("the hand-made arm reads the same from .gltf + .bin, a data URI and .glb", "[gltf]") {
    for (const char* name : {"gltf/arm.gltf", "gltf/arm_embedded.gltf", "gltf/arm.glb"}) {
        INFO(name);
        const GltfFile file = read_gltf(data_path(name));
        REQUIRE(file.characters.size() == 1);
        const GltfCharacter& ch = file.characters.front();
        CHECK(ch.name ==
              "arm" + std::string(std::string(name).find("embedded") != std::string::npos ? "_embedded" : ""));
        REQUIRE(ch.skeleton.size() == 2);
        CHECK(ch.skeleton.joints[0].name == "root");
        CHECK(ch.skeleton.joints[1].name == "tip");
        CHECK(ch.skeleton.joints[1].parent == 0);
        CHECK(ch.skeleton.joints[1].inverse_bind[3][1] == Approx(-0.5));
        REQUIRE(ch.clips.size() == 1);
        const RawClip& clip = ch.clips.front();
        CHECK(clip.name == "wave");
        CHECK(clip.duration() == Approx(1.0));
        std::vector<Transform> pose(2);
        evaluate(clip, ch.skeleton, 0.5, pose);
        CHECK(glm::angle(pose[1].rotation) == Approx(0.8).epsilon(1e-6));
        CHECK(pose[0].translation.x == Approx(0.1).epsilon(1e-6)); // cubic key value
        CHECK(pose[1].scale.x == Approx(1.0));                     // step: still the first key
        evaluate(clip, ch.skeleton, 0.8, pose);
        CHECK(pose[1].scale.x == Approx(1.5));
        CHECK(ch.placement.translation == glm::dvec3(0.0));
    }
}

TEST_CASE("textures from data URIs and external files are embedded in the .glb", "[gltf]") {
    const GltfFile file = read_gltf(data_path("gltf/arm_textured.gltf"));
    REQUIRE(file.characters.size() == 1);
    GltfOutput output;
    output.characters.push_back(output_character(file.characters[0]));
    const std::string dir = scratch_dir("gltf_textured");
    const std::string out = dir + "/textured.glb";
    const WriteReport report = write_glb(output, out);
    CHECK(report.warnings.empty());
    std::string validator;
    CHECK(validates(out, &validator));
    CHECK(validator.find("0 warnings") != std::string::npos);
    // Both PNGs are inside the file now (the copy has no folder with pixel.png next to it).
    const std::string bytes = slurp(out);
    std::size_t pngs = 0;
    for (std::size_t at = bytes.find("\x89PNG"); at != std::string::npos; at = bytes.find("\x89PNG", at + 1))
        ++pngs;
    CHECK(pngs == 2);
    CHECK(bytes.find("pixel.png") == std::string::npos);
}

// A downloaded asset must not make the tools copy other files into the .glb they write: resource
// URIs that leave the asset's folder (.., absolute paths, schemes, a symbolic link out of the
// folder) are refused with the URI's place, and nothing of the outside file is read.
TEST_CASE("resource URIs that leave the asset's folder are refused, and their files are never read", "[gltf]") {
    const std::string root = scratch_dir("gltf_escape");
    const std::string dir = root + "/asset";
    std::filesystem::create_directories(dir + "/textures");
    const std::string png = slurp(data_path("gltf/pixel.png"));  // a real PNG, so it would embed
    std::ofstream(root + "/secret.png", std::ios::binary) << png;
    std::ofstream(dir + "/textures/pixel.png", std::ios::binary) << png;
    const std::string original = slurp(data_path("gltf/arm_textured.gltf"));
    const std::size_t at = original.find("\"pixel.png\"");
    REQUIRE(at != std::string::npos);
    const auto with_uri = [&](const std::string& name, const std::string& json_uri) {
        std::string text = original;
        text.replace(at, std::string("\"pixel.png\"").size(), "\"" + json_uri + "\"");
        const std::string path = dir + "/" + name;
        std::ofstream(path) << text;
        return path;
    };
    const auto pngs_in = [](const std::string& bytes) {
        std::size_t n = 0;
        for (std::size_t k = bytes.find("\x89PNG"); k != std::string::npos; k = bytes.find("\x89PNG", k + 1)) ++n;
        return n;
    };
    for (const std::string& uri : {std::string("../secret.png"), root + "/secret.png", "file://" + root + "/secret.png",
                                   std::string("textures/../../secret.png"), std::string("..\\\\secret.png")}) {
        INFO(uri);
        try {
            (void)read_gltf(with_uri("escape.gltf", uri));
            FAIL("read");
        } catch (const smd::Error& e) {
            const std::string what = e.what();
            CHECK(what.find("escape.gltf") != std::string::npos);
            CHECK(what.find("images[1].uri") != std::string::npos);
            CHECK(what.find("inside the asset's folder") != std::string::npos);
        }
    }
    // Inside the folder is fine, in a subfolder too: both PNGs are embedded.
    {
        const GltfFile file = read_gltf(with_uri("fine.gltf", "textures/pixel.png"));
        REQUIRE(file.characters.size() == 1);
        GltfOutput output;
        output.characters.push_back(output_character(file.characters[0]));
        (void)write_glb(output, root + "/fine.glb");
        CHECK(pngs_in(slurp(root + "/fine.glb")) == 2);
    }
    // A harmless URI naming a symbolic link out of the folder: the linked file is not read.
    std::error_code ec;
    std::filesystem::create_symlink(root + "/secret.png", dir + "/link.png", ec);
    if (!ec) {
        const GltfFile file = read_gltf(with_uri("link.gltf", "link.png"));
        REQUIRE(file.characters.size() == 1);
        GltfOutput output;
        output.characters.push_back(output_character(file.characters[0]));
        const WriteReport report = write_glb(output, root + "/link.glb");
        CHECK(pngs_in(slurp(root + "/link.glb")) == 1);  // the data: URI's, not the linked file
        CHECK(!report.warnings.empty());
    }
}

// An asset's external files are bounded (1 GiB in all): a buffer or image file beyond it is refused
// before a byte of it is read. Sparse files, so the test costs no disk or time.
TEST_CASE("external resources larger than the asset bound are refused unread", "[gltf]") {
    const std::string dir = scratch_dir("gltf_resource_bound");
    std::filesystem::copy_file(data_path("gltf/arm.gltf"), dir + "/arm.gltf",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(data_path("gltf/arm.bin"), dir + "/arm.bin",
                               std::filesystem::copy_options::overwrite_existing);
    REQUIRE(read_gltf(dir + "/arm.gltf").characters.size() == 1);
    std::filesystem::resize_file(dir + "/arm.bin", (std::uintmax_t{1} << 30) + 1);
    CHECK_THROWS_WITH(read_gltf(dir + "/arm.gltf"),
                      Contains(dir + "/arm.gltf: cannot load glTF") && Contains("arm.bin") &&
                          Contains("1073741825 bytes: an asset's external resources are limited to 1 GiB"));
    // An image file: not read either; the character still loads, without that texture, and says so
    // (as for an image behind a link out of the folder).
    std::filesystem::copy_file(data_path("gltf/arm_textured.gltf"), dir + "/arm_textured.gltf",
                               std::filesystem::copy_options::overwrite_existing);
    { std::ofstream(dir + "/pixel.png", std::ios::binary) << slurp(data_path("gltf/pixel.png")); }
    std::filesystem::resize_file(dir + "/pixel.png", (std::uintmax_t{1} << 30) + 1);
    const GltfFile file = read_gltf(dir + "/arm_textured.gltf");
    REQUIRE(file.characters.size() == 1);
    REQUIRE(file.warnings.size() == 1);
    CHECK_THAT(file.warnings[0], Contains("pixel.png : 1073741825 bytes: an asset's external resources are limited") &&
                                     Contains("image[1]"));
}

TEST_CASE("normalized integer rotations are dequantized", "[gltf]") {
    const GltfFile file = read_gltf(data_path("gltf/arm_quantized.gltf"));
    REQUIRE(file.characters.size() == 1);
    const GltfCharacter& ch = file.characters.front();
    std::vector<Transform> pose(2);
    evaluate(ch.clips.front(), ch.skeleton, 0.5, pose);
    CHECK(glm::angle(pose[1].rotation) == Approx(0.8).margin(1e-4));
}

TEST_CASE("two skins without shared joints are two characters, written together", "[gltf]") {
    const GltfFile file = read_gltf(data_path("gltf/two_arms.gltf"));
    REQUIRE(file.characters.size() == 2);
    CHECK(file.characters[0].name == "left");
    CHECK(file.characters[1].name == "right");
    // Both keep their common ancestor; the second arm's repeated names got suffixes.
    CHECK(file.characters[0].skeleton.joints[0].name == "stage");
    CHECK(file.characters[1].skeleton.joints[1].name == "root_2");
    REQUIRE(file.characters[1].clips.size() == 1);
    CHECK(file.characters[1].clips[0].tracks.size() == 1); // only the second tip's rotation
    const std::string dir = scratch_dir("gltf_two_arms");
    GltfOutput output;
    for (const GltfCharacter& ch : file.characters) {
        output.characters.push_back(output_character(ch));
        output.characters.back().animations.push_back({build_clip(ch.clips[0], ch.skeleton, 30.0), ""});
    }
    const std::string out = dir + "/two_arms.glb";
    write_glb(output, out);
    CHECK(validates(out));
    const GltfFile back = read_gltf(out);
    REQUIRE(back.characters.size() == 2);
    CHECK(back.characters[0].name == "left");
    CHECK(back.characters[0].skeleton.joints[0].name == "left_stage");
    CHECK(back.characters[1].skeleton.joints[0].name == "right_stage");
    CHECK(back.characters[1].skeleton.joints[1].name == "root_2");
    CHECK(back.characters[1].skeleton.size() == 3);
}

TEST_CASE("a generated skinned character writes, validates and reads back", "[gltf]") {
    const std::string dir = scratch_dir("gltf_generated");
    const Skeleton s = chain_skeleton();
    GltfOutput output;
    output.characters.push_back(output_character("mannequin", s, {box_mesh()}));
    output.characters.back().placement.translation = {1.0, 0.0, -2.0};
    output.characters.back().animations.push_back({bend_clip(s, "bend"), R"({"segments":[]})"});
    output.polylines.push_back({"doodle", {{0, 0, 0}, {0.5, 1, 0}, {1, 1.5, 0.5}}, {1, 0, 0, 1}});
    output.surfaces.push_back({"ground", {{-2, 0, -2}, {2, 0, 2}, {2, 0, -2}, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}}});
    const std::string out = dir + "/generated.glb";
    const WriteReport report = write_glb(output, out);
    CHECK(report.repaired_vertices == 1); // the vertex whose weights sum to 1.2
    CHECK(report.channels >= 2);
    std::string validator;
    CHECK(validates(out, &validator));
    CHECK(validator.find(" 0 errors") != std::string::npos);

    const GltfFile back = read_gltf(out);
    REQUIRE(back.characters.size() == 1);
    const GltfCharacter& ch = back.characters.front();
    CHECK(ch.name == "mannequin");
    CHECK(ch.placement.translation == glm::dvec3(1.0, 0.0, -2.0));
    REQUIRE(ch.skeleton.size() == 3);
    for (std::size_t j = 0; j < 3; ++j) {
        CHECK(ch.skeleton.joints[j].name == s.joints[j].name);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                CHECK(ch.skeleton.joints[j].inverse_bind[c][r] == Approx(s.joints[j].inverse_bind[c][r]).margin(1e-6));
    }
    REQUIRE(ch.clips.size() == 1);
    CHECK(ch.clips[0].name == "bend");
    const Clip clip = bend_clip(s, "bend");
    std::vector<Transform> pose(3);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        evaluate(ch.clips[0], ch.skeleton, double(f) / clip.rate_hz, pose);
        for (std::size_t j = 0; j < 3; ++j) {
            CHECK(near(pose[j].translation, clip.at(f, j).translation, 1e-6));
            CHECK(near(pose[j].rotation, clip.at(f, j).rotation, 1e-6));
        }
    }
    // Only the joints that move have channels: hips translation, spine rotation.
    CHECK(ch.clips[0].tracks.size() == 2);
    // The polyline is no character's: reported, not an error.
    CHECK(std::any_of(back.warnings.begin(), back.warnings.end(),
                      [](const std::string& w) { return w.find("doodle") != std::string::npos; }));
}

TEST_CASE("several characters in one file: unique names and a scene animation", "[gltf]") {
    const std::string dir = scratch_dir("gltf_several");
    const Skeleton s = chain_skeleton();
    GltfOutput output;
    for (int i = 0; i < 2; ++i) {
        output.characters.push_back(output_character("dancer", s, {box_mesh()}));
        output.characters.back().placement.translation = {double(i), 0.0, 0.0};
        output.characters.back().animations.push_back({bend_clip(s, "sequence", 30.0 + 10.0 * i), ""});
    }
    output.scene_extras_json = R"({"take":"main.smd.json"})";
    const std::string out = dir + "/two.glb";
    write_glb(output, out);
    CHECK(validates(out));
    const GltfFile back = read_gltf(out);
    REQUIRE(back.characters.size() == 2);
    CHECK(back.characters[0].name == "dancer");
    CHECK(back.characters[1].name == "dancer_2");
    CHECK(back.characters[0].skeleton.joints[0].name == "dancer_hips");
    CHECK(back.characters[1].skeleton.joints[0].name == "dancer_2_hips");
    CHECK(back.characters[1].placement.translation.x == Approx(1.0));
    for (const GltfCharacter& ch : back.characters) {
        REQUIRE(ch.clips.size() == 2);
        CHECK(find_clip(ch, "scene") != nullptr);
        CHECK(find_clip(ch, ch.name + "_sequence") != nullptr);
        CHECK(find_clip(ch, "scene")->duration() == Approx(1.0).margin(1e-6));
    }
}

TEST_CASE("a read character can be written twice into one file", "[gltf]") {
    const std::string dir = scratch_dir("gltf_twice");
    const GltfFile arm = read_gltf(data_path("gltf/arm.glb"));
    const GltfCharacter& ch = arm.characters.front();
    GltfOutput output;
    for (int i = 0; i < 2; ++i) {
        output.characters.push_back(output_character(ch));
        output.characters.back().placement.translation = {0.0, 0.0, double(i)};
        output.characters.back().animations.push_back({build_clip(ch.clips.front(), ch.skeleton, 30.0), ""});
    }
    const std::string out = dir + "/twice.glb";
    write_glb(output, out);
    CHECK(validates(out));
    const GltfFile back = read_gltf(out);
    REQUIRE(back.characters.size() == 2);
    CHECK(back.characters[0].skeleton.joints[1].name == "arm_tip");
    CHECK(back.characters[1].skeleton.joints[1].name == "arm_2_tip");
}

TEST_CASE("every shared character round-trips through write_glb", "[gltf][shared]") {
    const std::string dir = scratch_dir("gltf_round_trip");
    const char* files[] = {"gltf/threejs_RobotExpressive/RobotExpressive.glb",
                           "gltf/raylib/robot.glb",
                           "gltf/raylib/greenman.glb",
                           "gltf/quaternius_showcase/cyberpunk_pack_Character.glb",
                           "gltf/quaternius_showcase/mech_pack_Stan.glb",
                           "gltf/quaternius_showcase/platformer_game_pack_Character.glb",
                           "gltf/quaternius_showcase/single_knight_pack_KnightCharacter.glb"};
    int present = 0;
    for (const char* name : files) {
        const auto path = shared_data_path(name);
        if (!path) {
            WARN("not checked: ../shared/data/" << name << " is not present");
            continue;
        }
        ++present;
        SECTION(std::string(name) + " at 30 Hz") { round_trip(*path, 30.0, dir); }
        SECTION(std::string(name) + " at 240 Hz") { round_trip(*path, 240.0, dir); }
    }
    if (present == 0) SMD_SKIP("no shared character of ../shared/data/gltf is present");
}

TEST_CASE("RobotExpressive's two skins are one character with its morph weights", "[gltf][shared]") {
    const auto path = shared_data_path("gltf/threejs_RobotExpressive/RobotExpressive.glb");
    if (!path) {
        SMD_SKIP("../shared/data/gltf/threejs_RobotExpressive/RobotExpressive.glb is not present");
    }
    const GltfFile file = read_gltf(*path);
    REQUIRE(file.characters.size() == 1);
    const GltfCharacter& ch = file.characters.front();
    CHECK(ch.name == "RobotExpressive");
    CHECK(ch.skeleton.size() >= 43);
    CHECK(ch.skeleton.find("Torso"));
    CHECK(ch.skeleton.find("Hips"));
    CHECK(ch.clips.size() == 14);
    const RawClip* dance = find_clip(ch, "Dance");
    REQUIRE(dance != nullptr);
    CHECK(!dance->weights.empty());
    CHECK(dance->duration() == Approx(3.333).margin(0.01));
}

TEST_CASE("a file requiring KHR_draco_mesh_compression is rejected naming it", "[gltf]") {
    const std::string message = error_of([] { read_gltf(data_path("gltf/bad_draco_required.gltf")); });
    CHECK_THAT(message, Catch::Contains("bad_draco_required.gltf") && Catch::Contains("KHR_draco_mesh_compression"));
    const auto frog =
        shared_data_path("gltf/quaternius_showcase/ultimate_space_pack_Astronaut_FinnTheFrog-transformed.glb");
    if (!frog) {
        WARN("not checked: the shared Draco file is not present");
        return;
    }
    CHECK_THAT(error_of([&] { read_gltf(*frog); }),
               Catch::Contains("FinnTheFrog") && Catch::Contains("KHR_draco_mesh_compression"));
}

TEST_CASE("bad glTF input gives located errors", "[gltf]") {
    auto check = [](const char* name, const std::vector<std::string>& parts) {
        const std::string message = error_of([&] { read_gltf(data_path(std::string("gltf/") + name)); });
        INFO(message);
        CHECK_THAT(message, Catch::Contains(name));
        for (const std::string& part : parts)
            CHECK_THAT(message, Catch::Contains(part));
    };
    check("bad_truncated.glb", {"truncated", "GLB"});
    check("bad_corrupt_bin.gltf", {"bad_short.bin", "size mismatch"});
    check("bad_missing_bin.gltf", {"does_not_exist.bin", "not found"});
    check("bad_skin_without_ibm.gltf", {"skin 0 ('arm')", "inverseBindMatrices"});
    check("bad_accessor_out_of_bounds.gltf", {"accessor 0", "buffer view"});
    check("bad_node_cycle.gltf", {"cycle"});
    check("bad_animation_times.gltf", {"animation 'wave'", "'tip'", "increase"});
    check("bad_syntax.gltf", {"line 3", "not valid JSON"});
    check("no_such_file.glb", {"cannot open"});
    // Found by fuzz_gltf: nlohmann reports a number overflow as out_of_range, not parse_error.
    CHECK_THAT(error_of([] { parse_gltf(R"({"asset": {"version": "2.0"}, "x": 4e414})", "overflow.gltf"); }),
               Catch::Contains("overflow.gltf") && Catch::Contains("not valid JSON"));
    CHECK_THAT(error_of([] { parse_gltf(R"({"asset": {"version": "1.0"}})", "old.gltf"); }),
               Catch::Contains("only 2.x"));
}

TEST_CASE("a skin without inverse bind matrices is accepted on request, with a warning", "[gltf]") {
    GltfReadOptions options;
    options.allow_missing_inverse_bind_matrices = true;
    const GltfFile file = read_gltf(data_path("gltf/bad_skin_without_ibm.gltf"), options);
    REQUIRE(file.characters.size() == 1);
    CHECK(file.characters[0].skeleton.joints[1].inverse_bind == glm::dmat4(1.0));
    CHECK(std::any_of(file.warnings.begin(), file.warnings.end(),
                      [](const std::string& w) { return w.find("identity") != std::string::npos; }));
}

TEST_CASE("external resources are refused when parsing from memory", "[gltf]") {
    const std::string text = slurp(data_path("gltf/arm.gltf"));
    CHECK_THAT(error_of([&] { parse_gltf(text, "memory.gltf"); }),
               Catch::Contains("memory.gltf") && Catch::Contains("not allowed"));
    GltfReadOptions options;
    options.base_dir = data_path("gltf");
    CHECK(parse_gltf(text, "memory.gltf", options).characters.size() == 1);
}

TEST_CASE("truncated and corrupted GLB bytes never crash the reader", "[gltf]") {
    const std::string glb = slurp(data_path("gltf/arm.glb"));
    REQUIRE(glb.size() > 100);
    for (std::size_t n = 0; n < glb.size(); n += 7) {
        INFO("first " << n << " bytes");
        CHECK_THROWS_AS(parse_gltf(glb.substr(0, n), "cut.glb"), smd::Error);
    }
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<std::size_t> at(0, glb.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int i = 0; i < 300; ++i) {
        std::string bad = glb;
        for (int k = 0; k < 3; ++k)
            bad[at(rng)] = char(byte(rng));
        try {
            parse_gltf(bad, "flipped.glb");
        } catch (const smd::Error&) {
        }
    }
}

TEST_CASE("bad output is rejected before anything is written", "[gltf]") {
    const std::string dir = scratch_dir("gltf_bad_output");
    const Skeleton s = chain_skeleton();
    GltfOutput output;
    output.characters.push_back(output_character("c", s, {box_mesh()}));
    const Clip bend = bend_clip(s, "bend");
    const Clip clip(bend.name, 2, bend.frame_count(), bend.rate_hz); // the skeleton has 3 joints
    output.characters.back().animations.push_back({clip, ""});
    const std::string out = dir + "/bad.glb";
    CHECK_THAT(error_of([&] { write_glb(output, out); }),
               Catch::Contains("bad.glb") && Catch::Contains("character 'c'") && Catch::Contains("animation 'bend'"));
    CHECK(!std::filesystem::exists(out));
    output.characters.back().animations.back() = {bend_clip(s, "bend"), "{not json"};
    CHECK_THAT(error_of([&] { write_glb(output, out); }), Catch::Contains("extras are not valid JSON"));
    output.characters.back().animations.clear();
    output.polylines.push_back({"dot", {{0, 0, 0}}, {1, 1, 1, 1}});
    CHECK_THAT(error_of([&] { write_glb(output, out); }), Catch::Contains("polyline 'dot'"));
    CHECK(!std::filesystem::exists(out));
    output.polylines.clear();
    output.surfaces.push_back({"sliver", {{0, 0, 0}, {1, 0, 0}}});
    CHECK_THAT(error_of([&] { write_glb(output, out); }), Catch::Contains("surface 'sliver'") && Catch::Contains("3 points"));
    CHECK(!std::filesystem::exists(out));
}
