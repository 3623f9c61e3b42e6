// Rebasing a library's clip files from the folder it was read from to the folder it is written to
// (library_paths.hpp): what a tool that writes a library it read (smd-learn -o elsewhere/) must do
// for its clips to keep resolving.
#include <smd/library_paths.hpp>

#include <filesystem>
#include <system_error>

namespace smd {

namespace {

namespace fs = std::filesystem;

// The folder a library path lives in, absolute, with symbolic links resolved as far as it exists.
fs::path folder_of(const std::string& path) {
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    const fs::path folder = path == "-" ? cwd : fs::absolute(fs::path(path), ec).parent_path();
    const fs::path resolved = fs::weakly_canonical(folder, ec);
    return ec ? folder.lexically_normal() : resolved;
}

} // namespace

Library rebase_library_paths(const Library& library, const std::string& from_path, const std::string& to_path) {
    const fs::path from = folder_of(from_path);
    const fs::path to = folder_of(to_path);
    Library out = library;
    if (from == to) return out;
    for (ActionSpec& action : out.actions) {
        if (!action.clip || action.clip->file.empty()) continue;
        const fs::path file(action.clip->file);
        if (file.is_absolute()) continue;
        std::error_code ec;
        fs::path target = fs::weakly_canonical(from / file, ec);
        if (ec) target = (from / file).lexically_normal();
        const fs::path relative = target.lexically_relative(to);
        action.clip->file = relative.empty() ? target.generic_string() : relative.generic_string();
    }
    return out;
}

} // namespace smd
