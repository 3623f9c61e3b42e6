#pragma once
// The bytes of an input file for a reader (docs/reading.md): a regular file is mapped read-only
// (no copy and no zeroed buffer: the reader walks the page cache), anything else — a pipe, "-",
// a device — is read whole with smd::read_text. Errors are smd::Error naming the file.

#include <cstddef>
#include <string>
#include <string_view>

namespace smd::internal {

class FileText {
public:
    explicit FileText(const std::string& path);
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
