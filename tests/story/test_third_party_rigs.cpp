// Third-party game rigs stay whole (issue 21): RobotExpressive and two Quaternius characters
// (../shared/data/gltf, CC0; skipped with a message when absent) keep their feet as IK bones under
// the root, beside the legs. The bundled doodle (data/examples/main.smd.json), recognized with the
// default library and played through a hand-written mapping of its actions to each character's own
// clips, must keep every attachment (a helper that stays with a body joint in the character's own
// clips) within 3 % of the character's height of what its own clips show.
#include <smd/animation/action_clips.hpp>
#include <smd/animation/attachments.hpp>
#include <smd/animation/scene_transfer.hpp>
#include <smd/io.hpp>
#include <smd/recognition/recognize.hpp>

#include "../animation/transfer_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

namespace an = smd::animation;

namespace {

// The character's own clip for an action, by the names game packs use ("CharacterArmature|Walk").
std::optional<std::string> own_clip(const an::CharacterFile& file, const std::string& action) {
    static const std::map<std::string, std::vector<std::string>> names{
        {"Walk", {"walk", "walking"}},     {"Idle", {"idle", "idle_neutral"}}, {"Jump", {"jump"}},
        {"Punch", {"punch", "punch_right"}}, {"Greet", {"wave"}},             {"Dance", {"dance"}},
        {"Kick", {"kick", "kick_right"}}};
    const auto it = names.find(action);
    if (it == names.end()) return std::nullopt;
    for (const std::string& wanted : it->second)
        for (const an::RawClip& c : file.clips) {
            std::string n = c.name.substr(c.name.find('|') == std::string::npos ? 0 : c.name.find('|') + 1);
            std::transform(n.begin(), n.end(), n.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
            if (n == wanted) return c.name;
        }
    return std::nullopt;
}

} // namespace

TEST_CASE("third-party rigs keep their IK feet on their legs through the transfer of the bundled doodle",
          "[story][rigs][shared]") {
    const std::string library_path = smd::test::default_library_path();
    const smd::Library library = smd::read_library(library_path);
    const std::filesystem::path examples = std::filesystem::path(library_path).parent_path().parent_path() / "examples";
    const smd::Take take = smd::read_take((examples / "main.smd.json").string());
    const smd::ActionList actions = smd::recognition::recognize(take, library);
    int checked = 0;
    for (const char* name : {"gltf/threejs_RobotExpressive/RobotExpressive.glb",
                             "gltf/quaternius_showcase/cyberpunk_pack_Character.glb",
                             "gltf/quaternius_showcase/platformer_game_pack_Character.glb"}) {
        const auto path = smd::test::shared_data_path(name);
        if (!path) {
            WARN("not checked: ../shared/data/" << name << " is not present");
            continue;
        }
        INFO(name);
        const an::CharacterFile file = an::read_character_file(*path);
        smd::Library mapped = library;
        int own = 0;
        for (smd::ActionSpec& a : mapped.actions) {
            a.clip.reset();
            if (const auto clip = own_clip(file, a.name)) {
                a.clip = smd::ClipRef{*path, *clip};
                ++own;
            }
        }
        REQUIRE(own >= 4);
        an::ActionClipOptions options;
        options.character_file = *path;
        const an::ActionClipSet set = an::load_action_clips(mapped, library_path, options);
        const std::vector<an::Attachment>& attached = set.rig.partition.attachments;
        const glm::dmat4 placement = an::to_matrix(set.rig.placement);
        const double height = an::rest_height(set.rig.skeleton, placement);
        std::string which;
        for (const an::Attachment& a : attached)
            which += set.rig.skeleton.joints[a.joint].name + " on " + set.rig.skeleton.joints[a.anchor].name + ", ";
        INFO("attachments: " << which << "height " << height);
        // Both feet, on their shins; the pole targets swing free (1.5–12 % of the height from any joint).
        REQUIRE(attached.size() == 2);
        for (const an::Attachment& a : attached) {
            const std::string helper = set.rig.skeleton.joints[a.joint].name;
            const std::string anchor = set.rig.skeleton.joints[a.anchor].name;
            CHECK(helper.starts_with("Foot."));
            CHECK(anchor == "LowerLeg." + helper.substr(5));
        }
        // What the character's own clips show: each attachment's largest distance from its mean place.
        std::vector<double> own_error(attached.size(), 0.0);
        for (const an::RawClip& raw : file.clips) {
            const std::vector<double> e =
                an::attachment_errors(set.rig.skeleton, attached, an::build_clip(raw, file.skeleton, 30.0), placement);
            for (std::size_t k = 0; k < e.size(); ++k)
                own_error[k] = std::max(own_error[k], e[k]);
        }
        an::SceneParams params;
        const an::Scene scene = an::transfer_scene(take, actions, set, an::Ground::plane(), params);
        REQUIRE(scene.gltf.characters.size() == 1);
        const an::GltfOutputCharacter& c = scene.gltf.characters[0];
        const std::vector<double> out = an::attachment_errors(c.skeleton, attached, c.animations.front().clip,
                                                              an::to_matrix(c.placement));
        for (std::size_t k = 0; k < attached.size(); ++k) {
            INFO(set.rig.skeleton.joints[attached[k].joint].name << ": " << out[k] / height * 100.0
                                                                 << " % of the height off, own clips "
                                                                 << own_error[k] / height * 100.0 << " %");
            CHECK(out[k] <= own_error[k] + 0.03 * height);
        }
        ++checked;
    }
    if (checked == 0) SMD_SKIP("no third-party character in ../shared/data/gltf; nothing checked");
}
