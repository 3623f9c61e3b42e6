#pragma once
// The bytes of an input file for a reader (docs/reading.md): a regular file is mapped read-only
// (no copy and no zeroed buffer: the reader walks the page cache), anything else — a pipe, "-",
// a device — is read whole with smd::read_text. Errors are smd::Error naming the file.

#include <smd/io.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace smd::internal {

// "4 GiB", "256 MiB", "1000 bytes": a size as the limits' messages give it.
std::string format_bytes(std::uint64_t bytes);

class FileText {
public:
    // Refuses, with an Error naming the file, an input of more than max_bytes (smd::kMaxReadBytes).
    explicit FileText(const std::string& path, std::uint64_t max_bytes = kMaxReadBytes);
    ~FileText();
    FileText(const FileText&) = delete;
    FileText& operator=(const FileText&) = delete;

    std::string_view view() const noexcept { return m_map ? std::string_view(m_map, m_size) : std::string_view(m_text); }

private:
    const char* m_map = nullptr;
    std::size_t m_size = 0;
    std::string m_text;
};

} // namespace smd::internal
