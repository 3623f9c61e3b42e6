// library_paths.hpp: a library written into another folder than the one it was read from keeps naming
// the same clip files — relative paths rebased, lexically normal; absolute ones kept.
#include <smd/io.hpp>
#include <smd/library_paths.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

smd::Library library_with(const std::string& file) {
    smd::Library library;
    smd::ActionSpec walk;
    walk.name = "Walk";
    walk.pattern = "(T_Z)+";
    walk.clip = smd::ClipRef{file, "Walk"};
    smd::ActionSpec idle;
    idle.name = "Idle";
    idle.pattern = "(T_STILL)+";
    library.actions = {walk, idle};
    return library;
}

} // namespace

TEST_CASE("relative clip files are rebased to the folder the library is written to") {
    const fs::path root = fs::path(smd::test::scratch_dir("library_paths"));
    fs::create_directories(root / "data" / "actions");
    fs::create_directories(root / "data" / "characters");
    fs::create_directories(root / "elsewhere" / "deeper");
    std::ofstream(root / "data" / "characters" / "mannequin.glb") << "glTF";
    const std::string from = (root / "data" / "actions" / "default.library.json").string();
    const smd::Library library = library_with("../characters/mannequin.glb");

    auto rebased = [&](const fs::path& to) {
        return smd::rebase_library_paths(library, from, to.string()).actions[0].clip->file;
    };
    CHECK(rebased(root / "elsewhere" / "my.library.json") == "../data/characters/mannequin.glb");
    CHECK(rebased(root / "elsewhere" / "deeper" / "my.library.json") == "../../data/characters/mannequin.glb");
    CHECK(rebased(root / "data" / "my.library.json") == "characters/mannequin.glb");
    CHECK(rebased(root / "data" / "characters" / "my.library.json") == "mannequin.glb");
    CHECK(rebased(root / "data" / "actions" / "other.library.json") == "../characters/mannequin.glb");
    // A relative target is relative to the working folder, like any path a tool is given.
    const fs::path cwd = fs::current_path();
    fs::current_path(root);
    CHECK(rebased("elsewhere/./my.library.json") == "../data/characters/mannequin.glb");
    CHECK(smd::rebase_library_paths(library, from, "-").actions[0].clip->file == "data/characters/mannequin.glb");
    fs::current_path(cwd);

    // Whatever the folders, the rebased path names the same file from its new folder.
    const fs::path to = root / "elsewhere" / "deeper" / "my.library.json";
    smd::write_library(smd::rebase_library_paths(library, from, to.string()), to.string());
    const smd::Library back = smd::read_library(to.string());
    CHECK(
        fs::equivalent(to.parent_path() / back.actions[0].clip->file, root / "data" / "characters" / "mannequin.glb"));
    CHECK_FALSE(back.actions[1].clip); // actions without a clip stay so
}

TEST_CASE("absolute clip files are kept, and messy relative ones come out lexically normal") {
    const fs::path root = fs::path(smd::test::scratch_dir("library_paths_absolute"));
    fs::create_directories(root / "a" / "b");
    fs::create_directories(root / "c");
    const std::string absolute = (root / "x.glb").string();
    CHECK(smd::rebase_library_paths(library_with(absolute), (root / "a" / "l.json").string(),
                                    (root / "c" / "l.json").string())
              .actions[0]
              .clip->file == absolute);
    CHECK(smd::rebase_library_paths(library_with("./b/../b//y.glb"), (root / "a" / "l.json").string(),
                                    (root / "c" / "l.json").string())
              .actions[0]
              .clip->file == "../a/b/y.glb");
}
