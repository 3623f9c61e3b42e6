// load_action_clips on a character that is not the file the library names: a library entry's
// animation is looked up by name in the character being animated, so the bundled puppet (built from
// the mannequin's clips) plays every action of the default library — whose entries name
// mannequin.glb — with its own clip and no fallback; only an animation the character lacks falls back.

#include "transfer_fixture.hpp"
#include "test_support.hpp"

#include <smd/animation/action_clips.hpp>
#include <smd/animation/attachments.hpp>
#include <smd/animation/gltf.hpp>
#include <smd/io.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>

#include <filesystem>
#include <string>

using namespace smd::animation;

namespace {

std::string project_data(const std::string& name) {
    return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / name).lexically_normal().string();
}

ActionClipOptions on_character(const std::string& file) {
    ActionClipOptions options;
    options.character_file = file;
    return options;
}

const ActionClipSet& puppet_clips() {
    static const ActionClipSet set = [] {
        const smd::Library library = smd::read_library(smd::test::default_library_path());
        return load_action_clips(library, smd::test::default_library_path(),
                                 on_character(project_data("characters/puppet.glb")));
    }();
    return set;
}

// The actions the default library's interactions' roles perform (Kiss, Slap, Slapped, §6.5): played
// by the character's animation of their name.
std::set<std::string> role_actions() { return {"Kiss", "Slap", "Slapped"}; }

// Every fallback (none expected but those a test makes).
const std::map<std::string, std::string>& other_fallbacks(const ActionClipSet& set) { return set.fallbacks; }

} // namespace

TEST_CASE("the puppet plays every action of the default library with its own clip", "[action-clips]") {
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    const ActionClipSet& set = puppet_clips();
    CHECK(set.character.name == "puppet");
    for (const auto& [action, why] : other_fallbacks(set))
        FAIL_CHECK(action << ": " << why);
    for (const std::string& role : role_actions()) {
        INFO("role action " << role);
        CHECK(set.clips.at(role).clip_name == role);
        CHECK(set.clips.at(role).in_place);
    }
    REQUIRE(set.clips.size() == library.actions.size() + role_actions().size());
    for (const smd::ActionSpec& action : library.actions) {
        INFO("action " << action.name);
        REQUIRE(action.clip);
        // The library names the mannequin's file; the clip played is the puppet's of that name.
        CHECK(action.clip->file.find("mannequin") != std::string::npos);
        const auto it = set.clips.find(action.name);
        REQUIRE(it != set.clips.end());
        const ActionClip& c = it->second;
        CHECK(c.clip_name == action.clip->animation);
        CHECK(c.cyclic == action.cyclic);
        CHECK(c.clip.joint_count() == set.rig.skeleton.size());
        CHECK(c.clip.frame_count() > 10);
        // Stages from puppet.stages.json, beside the character's file.
        CHECK(c.stages.source == StageSource::manual);
    }
}

TEST_CASE("the puppet's clips are its own: its walk strides shorter than the mannequin's", "[action-clips]") {
    const ActionClipSet& puppet = puppet_clips();
    const ActionClipSet& mannequin = smd::test::mannequin_clips();
    CHECK(other_fallbacks(mannequin).empty());
    CHECK(mannequin.character.name == "mannequin");
    CHECK(puppet.rig.skeleton.size() == mannequin.rig.skeleton.size());
    // Its legs are the mannequin's scaled by 0.8, and so are the strides of its travelling clips.
    for (const char* name : {"Walk", "Walk Back", "Side Walk Left"}) {
        INFO(name);
        const double p = puppet.clips.at(name).stride_m, m = mannequin.clips.at(name).stride_m;
        CHECK(p == Approx(0.8 * m).epsilon(0.02));
    }
    // Its hips stand lower: the root's height in the first frame of Idle.
    const double puppet_hips = puppet.clips.at("Idle").clip.frame(0)[0].translation.y;
    const double mannequin_hips = mannequin.clips.at("Idle").clip.frame(0)[0].translation.y;
    CHECK(puppet_hips == Approx(0.8 * mannequin_hips).epsilon(0.01));
}

TEST_CASE("an animation the character lacks still falls back, naming the file and the animation", "[action-clips]") {
    smd::Library library = smd::read_library(smd::test::default_library_path());
    for (smd::ActionSpec& action : library.actions)
        if (action.name == "Stomp") {
            action.name = "Stamp Hard"; // no clip of this name or of its entry's anywhere
            action.clip->animation = "Stamp";
        }
    const ActionClipSet set = load_action_clips(library, smd::test::default_library_path(),
                                                on_character(project_data("characters/puppet.glb")));
    REQUIRE(other_fallbacks(set).size() == 1);
    const std::string& why = set.fallbacks.at("Stamp Hard");
    INFO(why);
    CHECK(why.find("'Stamp'") != std::string::npos);
    CHECK(why.find("puppet.glb") != std::string::npos);
    CHECK(why.find("plays 'Idle'") != std::string::npos);
    CHECK(set.clips.at("Stamp Hard").clip_name == "Idle");
    CHECK(set.clips.size() == library.actions.size() + role_actions().size());

    // On the library's own file the message is the one it always was.
    const ActionClipSet own = load_action_clips(library, smd::test::default_library_path());
    REQUIRE(own.fallbacks.count("Stamp Hard") == 1);
    CHECK(own.fallbacks.at("Stamp Hard").find("names animation 'Stamp', which") != std::string::npos);
}

TEST_CASE("an entry's missing animation gives way to the character's clip named like the action", "[action-clips]") {
    smd::Library library = smd::read_library(smd::test::default_library_path());
    for (smd::ActionSpec& action : library.actions)
        if (action.name == "Stomp") action.clip->animation = "Stamp";
        else if (action.name == "Greet") action.clip->animation = "Hello there";
    const ActionClipSet set = load_action_clips(library, smd::test::default_library_path(),
                                                on_character(project_data("characters/puppet.glb")));
    CHECK(other_fallbacks(set).empty());
    CHECK(set.clips.at("Stomp").clip_name == "Stomp");
    CHECK(set.clips.at("Greet").clip_name == "Greet");
    REQUIRE(set.notes.size() == 1);
    CHECK(set.notes[0] == project_data("characters/puppet.glb") + ": plays its own clips for Stomp 'Stomp', Greet 'Greet'");
}

TEST_CASE("a library entry naming another file plays the animation of that name in the character", "[action-clips]") {
    // One entry names a file that does not even exist: the character being animated (the
    // mannequin, the file of the first entry) has the animation, so it plays it.
    smd::Library library = smd::read_library(smd::test::default_library_path());
    for (smd::ActionSpec& action : library.actions)
        if (action.name == "Punch") action.clip->file = "elsewhere/boxer.glb";
    const ActionClipSet set = load_action_clips(library, smd::test::default_library_path());
    CHECK(other_fallbacks(set).empty());
    CHECK(set.clips.at("Punch").clip_name == "Punch");
}

TEST_CASE("the scale rule: a person-sized character keeps its units, an implausible one is sized to a person",
          "[action-clips][scale]") {
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    const std::string mannequin = project_data("characters/mannequin.glb");
    // The mannequin (its joints span 1.72 m): automatic keeps it, with no warning about its size.
    ActionClipOptions automatic = on_character(mannequin);
    automatic.scale = 0.0;
    const ActionClipSet kept = load_action_clips(library, smd::test::default_library_path(), automatic);
    CHECK(kept.scale == 1.0);
    for (const std::string& w : kept.warnings)
        CHECK(w.find("tall") == std::string::npos);
    // The mannequin written at twice its size (a file in other units): 3.44 m of joints.
    const CharacterFile file = read_character_file(mannequin);
    GltfOutput out;
    out.characters.push_back(output_character(file));
    out.characters.back().placement.scale *= 2.0;
    for (const RawClip& raw : file.clips)
        if (raw.name == "Idle" || raw.name == "Walk") out.characters.back().animations.push_back({build_clip(raw, file.skeleton, 30.0), ""});
    const std::string big = (std::filesystem::path(smd::test::scratch_dir("scale_rule")) / "giant.glb").string();
    write_glb(out, big);
    ActionClipOptions on_big = on_character(big);
    on_big.scale = 0.0;
    const ActionClipSet sized = load_action_clips(library, smd::test::default_library_path(), on_big);
    const double height = rest_height(sized.character.skeleton, to_matrix(sized.character.placement));
    CHECK(height == Approx(2.0 * 1.72).margin(0.01));
    CHECK(sized.scale == Approx(1.7 / height));
    CHECK(rest_height(sized.rig.skeleton, to_matrix(sized.rig.placement)) == Approx(1.7));
    const auto said = [](const ActionClipSet& s, const std::string& what) {
        return std::count_if(s.warnings.begin(), s.warnings.end(), [&](const std::string& w) { return w == what; });
    };
    CHECK(said(sized, big + ": its skeleton is 3.44 m tall in its file's units (a person's, about 1.70 m): "
                      "scaled by 0.494 (--scale 1 keeps its units, --scale S sets its size)") == 1);
    // A given scale is applied as is, and warned about when the result is implausible.
    ActionClipOptions given = on_character(big);
    given.scale = 1.0;
    const ActionClipSet as_is = load_action_clips(library, smd::test::default_library_path(), given);
    CHECK(as_is.scale == 1.0);
    CHECK(said(as_is, big + ": its skeleton is 3.44 m tall at --scale 1, beside a person-sized doodle "
                      "(--scale auto sizes it to a person's 1.70 m)") == 1);
    given.scale = 0.5;
    const ActionClipSet halved = load_action_clips(library, smd::test::default_library_path(), given);
    for (const std::string& w : halved.warnings)
        CHECK(w.find("tall") == std::string::npos);
    given.scale = -1.0;
    CHECK_THROWS_WITH(load_action_clips(library, smd::test::default_library_path(), given),
                      Catch::Contains("scale must be positive (or 0: automatic)"));
}

TEST_CASE("a missing animation's message says which near one was meant, by its name after an armature prefix too",
          "[clips][messages]") {
    smd::animation::CharacterFile file;
    file.file = "hero.glb";
    for (const char* name : {"CharacterArmature|Walk", "CharacterArmature|Idle", "Wave"}) {
        smd::animation::RawClip clip;
        clip.name = name;
        file.clips.push_back(clip);
    }
    CHECK(smd::test::error_of([&] { (void)smd::animation::find_clip(file, "Wvae"); }) ==
          "hero.glb: has no animation 'Wvae' (did you mean 'Wave'?) (it has 'CharacterArmature|Walk', "
          "'CharacterArmature|Idle', 'Wave')");
    CHECK(smd::test::error_of([&] { (void)smd::animation::find_clip(file, "Walk"); }) ==
          "hero.glb: has no animation 'Walk' (did you mean 'CharacterArmature|Walk'?) (it has "
          "'CharacterArmature|Walk', 'CharacterArmature|Idle', 'Wave')");
    CHECK(smd::test::error_of([&] { (void)smd::animation::find_clip(file, "Jump"); }) ==
          "hero.glb: has no animation 'Jump' (it has 'CharacterArmature|Walk', 'CharacterArmature|Idle', 'Wave')");
}
