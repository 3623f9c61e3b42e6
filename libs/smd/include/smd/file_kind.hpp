#pragma once
// What a file given where JSON was expected is instead — a binary glTF, a BVH, a compressed or
// binary file, an empty one — told by its first bytes, so that the reader's error says what the
// file is, what was expected and what to do, rather than "line 1, column 1: syntax error".

#include <optional>
#include <string>
#include <string_view>

namespace smd {

struct ForeignFile {
    std::string what; // "a binary glTF (.glb)"
    std::string hint; // what reads such a file, or what to do with it
};

// The kind of a document that cannot be JSON, by its first bytes: a binary glTF ("glTF" magic), a BVH
// ("HIERARCHY"), gzip, zip, an empty file, or binary data (a NUL byte or invalid UTF-8 before any
// JSON). Nullopt for text that starts like JSON ('{', '['), and for anything else: the JSON reader
// then says where the text goes wrong.
std::optional<ForeignFile> foreign_file(std::string_view text);

// Throws smd::Error at `source` when foreign_file() recognizes `text`: "is a binary glTF (.glb), not
// <expected>; <hint>", `expected` saying what was wanted (e.g. "an smd-take/1 take (JSON)").
void reject_foreign_file(std::string_view text, const std::string& source, std::string_view expected);

} // namespace smd
