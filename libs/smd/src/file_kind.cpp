// What a file that should be JSON is instead (file_kind.hpp): the magic numbers of the files users
// mix up with ours — glTF 2.0's binary container ("glTF", Khronos glTF 2.0 §4.4), BVH's "HIERARCHY"
// keyword, gzip (RFC 1952: 1f 8b) and zip ("PK\3\4") — and binary data, told by a NUL byte or a byte
// sequence that is not UTF-8 (RFC 3629) among the first kilobytes.
#include <smd/error.hpp>
#include <smd/file_kind.hpp>

#include <algorithm>
#include <cstdio>

namespace smd {

namespace {

constexpr std::size_t kSniffBytes = 4096;

bool continuation(unsigned char c) { return (c & 0xC0) == 0x80; }

// The offset of the first byte of `text` that is NUL or starts no valid UTF-8 sequence, if any. A
// sequence cut by the end of `text` is accepted (the sniffed prefix may cut one).
std::optional<std::size_t> first_binary_byte(std::string_view text) {
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == 0) return i;
        std::size_t length = 1;
        if (c >= 0x80) {
            if (c >= 0xC2 && c <= 0xDF)
                length = 2;
            else if (c >= 0xE0 && c <= 0xEF)
                length = 3;
            else if (c >= 0xF0 && c <= 0xF4)
                length = 4;
            else
                return i;
            for (std::size_t k = 1; k < length && i + k < text.size(); ++k)
                if (!continuation(static_cast<unsigned char>(text[i + k]))) return i;
        }
        i += length;
    }
    return std::nullopt;
}

} // namespace

std::optional<ForeignFile> foreign_file(std::string_view text) {
    if (text.starts_with("glTF"))
        return ForeignFile{"a binary glTF (.glb)",
                           "a .glb holds characters or an animated scene (smd-view shows it; smd-stylize, smd-extract "
                           "and smd-transfer --character read it)"};
    if (text.starts_with("\x1f\x8b")) return ForeignFile{"gzip-compressed", "decompress it first (gunzip -k FILE)"};
    if (text.starts_with("PK\x03\x04")) return ForeignFile{"a zip archive", "extract it first (unzip FILE)"};
    std::string_view rest = text.substr(0, kSniffBytes);
    if (rest.starts_with("\xEF\xBB\xBF")) rest.remove_prefix(3);
    const std::size_t start = rest.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos) return std::nullopt;
    rest.remove_prefix(start);
    if (rest.front() == '{' || rest.front() == '[') return std::nullopt;
    if (rest.starts_with("HIERARCHY"))
        return ForeignFile{"a BVH motion capture",
                           "smd-stylize and smd-extract read BVH (smd-extract FILE --joint NAME writes a joint's "
                           "path as a take)"};
    if (const auto bad = first_binary_byte(text.substr(0, kSniffBytes))) {
        char byte[8];
        std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(text[*bad])));
        return ForeignFile{"binary data", std::string("byte ") + byte + " at offset " + std::to_string(*bad) +
                                              " is not UTF-8 text (is this the file you meant?)"};
    }
    return std::nullopt;
}

void reject_foreign_file(std::string_view text, const std::string& source, std::string_view expected) {
    if (const auto kind = foreign_file(text))
        throw Error(Location{source, {}, {}, {}},
                    "is " + kind->what + ", not " + std::string(expected) + "; " + kind->hint);
}

} // namespace smd
