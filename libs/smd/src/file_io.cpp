// Reading and atomically writing whole text files (io.hpp, docs/tools.md#common-contract: tools write
// -o FILE atomically, "-" is a pipe), and format detection by the declared "format" member. POSIX calls
// are used directly so that every failure has its errno for the message.
#include <smd/error.hpp>
#include <smd/io.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <utility>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace smd {

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

namespace {


[[noreturn]] void fail_errno(const std::string& path, const std::string& what, int error) {
    throw Error(Location{path, {}, {}, {}}, what + ": " + std::strerror(error));
}

// Closes a descriptor on scope exit unless released.
class Descriptor {
public:
    explicit Descriptor(int fd) : m_fd(fd) {}
    Descriptor(const Descriptor&) = delete;
    Descriptor(Descriptor&& other) noexcept : m_fd(other.release()) {}
    Descriptor& operator=(const Descriptor&) = delete;
    ~Descriptor() {
        if (m_fd >= 0) ::close(m_fd);
    }
    int get() const noexcept { return m_fd; }
    int release() noexcept { return std::exchange(m_fd, -1); }

private:
    int m_fd;
};

bool write_all(int fd, std::string_view content) {
    const char* data = content.data();
    std::size_t left = content.size();
    while (left > 0) {
        const ssize_t written = ::write(fd, data, left);
        if (written < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        data += written;
        left -= static_cast<std::size_t>(written);
    }
    return true;
}

std::atomic<unsigned> g_temp_counter{0};

// Opens `path` to read and fills `info`; a folder is refused (EISDIR). Errors name the path.
Descriptor open_for_reading(const std::string& path, struct stat& info) {
    int fd = -1;
    do {
        fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) fail_errno(path, "cannot open", errno);
    Descriptor file(fd);
    if (::fstat(fd, &info) != 0) fail_errno(path, "cannot read", errno);
    if (S_ISDIR(info.st_mode)) fail_errno(path, "cannot read", EISDIR);
    return file;
}

} // namespace

const char* to_string(Format format) noexcept {
    switch (format) {
    case Format::take: return "smd-take/1";
    case Format::stream: return "smd-stream/1";
    case Format::library: return "smd-library/1";
    case Format::actions: return "smd-actions/1";
    case Format::unknown: return "unknown";
    }
    return "unknown";
}

namespace {

[[noreturn]] void too_large(const std::string& path, std::uint64_t max_bytes) {
    throw Error(Location{display_name(path), {}, {}, {}},
                "more than " + internal::format_bytes(max_bytes) + ", the most a reader takes in (smd::kMaxReadBytes)");
}

} // namespace

std::string read_text(const std::string& path, std::uint64_t max_bytes) {
    if (path.empty()) throw Error("cannot open a file with an empty name");
    struct stat info {};
    // Standard input is read from its descriptor (nothing here reads it through std::cin first).
    const Descriptor opened = path == "-" ? Descriptor(-1) : open_for_reading(path, info);
    const int fd = path == "-" ? STDIN_FILENO : opened.get();
    if (path == "-" && ::fstat(fd, &info) != 0) info = {};
    if (S_ISREG(info.st_mode) && static_cast<std::uint64_t>(info.st_size) > max_bytes) too_large(path, max_bytes);
    std::string text;
    std::size_t size = 0;
    // A regular file is read straight into its final buffer (one copy); a pipe or device in chunks.
    if (S_ISREG(info.st_mode) && info.st_size > 0) text.resize(static_cast<std::size_t>(info.st_size));
    char probe[1 << 16];
    for (;;) {
        // Reading into the spare buffer first tells the end of a file of the size it had from a pipe
        // or a file that grew, without growing the string for nothing.
        const bool full = size == text.size();
        char* into = full ? probe : text.data() + size;
        const std::size_t room = full ? sizeof probe : text.size() - size;
        const ssize_t got = ::read(fd, into, room);
        if (got < 0) {
            if (errno == EINTR) continue;
            if (path == "-") throw Error(Location{display_name(path), {}, {}, {}}, "cannot read standard input");
            fail_errno(path, "cannot read", errno);
        }
        if (got == 0) break;
        if (size + static_cast<std::size_t>(got) > max_bytes) too_large(path, max_bytes);
        if (full) {
            text.resize(size);
            text.append(probe, static_cast<std::size_t>(got));
            text.resize(std::max(text.size(), std::min(text.size() * 2, text.size() + (std::size_t{64} << 20))));
        }
        size += static_cast<std::size_t>(got);
    }
    text.resize(size);
    return text;
}

namespace internal {

std::string format_bytes(std::uint64_t bytes) {
    if (bytes >= (std::uint64_t{1} << 30) && bytes % (std::uint64_t{1} << 30) == 0)
        return std::to_string(bytes >> 30) + " GiB";
    if (bytes >= (std::uint64_t{1} << 20) && bytes % (std::uint64_t{1} << 20) == 0)
        return std::to_string(bytes >> 20) + " MiB";
    return std::to_string(bytes) + " bytes";
}

FileText::FileText(const std::string& path, std::uint64_t max_bytes) {
    if (path != "-" && !path.empty()) {
        struct stat info {};
        const Descriptor file = open_for_reading(path, info);
        const int fd = file.get();
        if (S_ISREG(info.st_mode) && static_cast<std::uint64_t>(info.st_size) > max_bytes) too_large(path, max_bytes);
        // Small files are read: a mapping costs more than it saves below a few pages.
        if (S_ISREG(info.st_mode) && info.st_size >= (1 << 16)) {
            const auto size = static_cast<std::size_t>(info.st_size);
            void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
            if (map != MAP_FAILED) {
                ::madvise(map, size, MADV_SEQUENTIAL);
                m_map = static_cast<const char*>(map);
                m_size = size;
                return;
            }
        }
    }
    m_text = read_text(path, max_bytes);
}

FileText::~FileText() {
    if (m_map) ::munmap(const_cast<char*>(m_map), m_size);
}

} // namespace internal

void write_text_atomic(const std::string& path, std::string_view content) {
    if (path == "-") {
        std::cout.write(content.data(), static_cast<std::streamsize>(content.size()));
        std::cout.flush();
        if (!std::cout) throw Error(Location{"<stdout>", {}, {}, {}}, "cannot write standard output");
        return;
    }
    if (path.empty()) throw Error("cannot write a file with an empty name");
    const std::filesystem::path target(path);
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    const std::string temp_name = "." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(g_temp_counter.fetch_add(1));
    const std::string temp = (folder / temp_name).string();

    int fd = -1;
    do {
        fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0) fail_errno(path, "cannot write (creating a temporary file in '" + folder.string() + "')", errno);
    Descriptor file(fd);
    auto abandon = [&](const std::string& what, int error) {
        if (file.get() >= 0) ::close(file.release());
        ::unlink(temp.c_str());
        fail_errno(path, what, error);
    };
    // Replacing a file keeps its permissions (the temp file was created with the umask's).
    struct stat existing {};
    if (::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)) ::fchmod(fd, existing.st_mode & 07777);
    if (!write_all(fd, content)) abandon("cannot write", errno);
    if (::fsync(fd) != 0) abandon("cannot write (fsync)", errno);
    if (::close(file.release()) != 0) abandon("cannot write (close)", errno);
    if (::rename(temp.c_str(), path.c_str()) != 0) abandon("cannot write (rename)", errno);
    // Make the rename itself durable; failing here loses nothing already written, so it is best effort.
    const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (folder_fd >= 0) {
        ::fsync(folder_fd);
        ::close(folder_fd);
    }
}

Format detect_format(std::string_view text) {
    const std::optional<std::string> declared = json::declared_format(text);
    if (!declared) return Format::unknown;
    for (Format format : {Format::take, Format::stream, Format::library, Format::actions})
        if (*declared == to_string(format)) return format;
    return Format::unknown;
}

} // namespace smd
