#pragma once
// The files an action library names (smd-library/1: each action's `clip.file`) are relative to the
// library's folder (docs/formats.md#action-library--smd-library1-libraryjson). A library read from
// one folder and written into another keeps naming the same files only if those paths are rebased.

#include <smd/library.hpp>

#include <string>

namespace smd {

// `library`, read from `from_path`, with every relative clip file rewritten to name the same file
// from `to_path`'s folder: relative again and lexically normal ("../characters/mannequin.glb" read
// from data/actions/ and written to out/ becomes "../data/characters/mannequin.glb"), or absolute
// when no relative path leads there. Absolute paths are kept. "-" stands for a library in (or
// written to) the working folder. Symbolic links in the two folders are resolved first, so that
// ".." climbs where the file system does.
Library rebase_library_paths(const Library& library, const std::string& from_path, const std::string& to_path);

} // namespace smd
