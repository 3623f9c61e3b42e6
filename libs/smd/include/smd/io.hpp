#pragma once
// Readers and writers of the four file formats (docs/formats.md): smd-take/1, smd-stream/1,
// smd-library/1 and smd-actions/1. Readers validate (validate.hpp) and throw smd::Error naming the
// file and the place; writers are atomic (temp file in the target folder, then rename) and "-" means
// standard input / standard output.

#include <smd/action_list.hpp>
#include <smd/error.hpp>
#include <smd/library.hpp>
#include <smd/take.hpp>
#include <smd/validate.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace smd {

enum class Format { take, stream, library, actions, unknown };

const char* to_string(Format format) noexcept;

// How a path is named in messages: "<stdin>" for "-", else the path as given.
std::string display_name(const std::string& path);

// The most a reader takes in: every file or stream read whole (read_text, and the readers built on
// it) stops at 4 GiB with an error naming the file, so that a pipe from /dev/zero or a runaway
// file ends rather than filling memory. An hour of four props at 1 kHz is about 1.3 GB of take.
inline constexpr std::uint64_t kMaxReadBytes = std::uint64_t{4} << 30;

// Whole file as text; "-" reads standard input. Throws Error{file} when it cannot be read or holds
// more than `max_bytes`.
std::string read_text(const std::string& path, std::uint64_t max_bytes = kMaxReadBytes);

// Writes `content` to `path` atomically (temp file + fsync + rename); "-" writes standard output.
// Nothing is left at `path` (nor a temp file) when writing fails.
void write_text_atomic(const std::string& path, std::string_view content);

// The format a document declares: its "format" member (first line for JSON Lines). Unknown when the
// text is not JSON or declares none of ours; never throws.
Format detect_format(std::string_view text);

// --- smd-take/1 -------------------------------------------------------------------------------
// `source` names the document in error messages (a path, or "<stdin>").
Take parse_take(std::string_view text, const std::string& source, const ValidateOptions& options = {});
Take read_take(const std::string& path, const ValidateOptions& options = {});
std::string format_take(const Take& take);  // quaternion rows, metres
void write_take(const Take& take, const std::string& path);

// --- smd-stream/1 (JSON Lines) ----------------------------------------------------------------
struct StreamReadResult {
    Take take;
    std::size_t records = 0;           // sample records read
    bool truncated_last_line = false;  // the last line was cut (capture interrupted): ignored
    std::vector<std::string> warnings; // located, human-readable (e.g. the truncated line)
};
StreamReadResult parse_stream(std::string_view text, const std::string& source, const ValidateOptions& options = {});
StreamReadResult read_stream(const std::string& path, const ValidateOptions& options = {});
// Header line: {"format":"smd-stream/1","rate_hz":..,"device":..,"tracks":[{"id","character"}..]}
std::string format_stream_header(const Take& take);
// One record line (with its '\n'): {"track":"left","t":0.011,"p":[x,y,z],"q":[w,x,y,z]}
std::string format_stream_record(const std::string& track_id, const Sample& sample);
// Header then every sample of every track, ordered by time (ties by track order).
std::string format_stream(const Take& take);
void write_stream(const Take& take, const std::string& path);

// Reads a take from either a smd-take/1 file or a smd-stream/1 capture (by its declared format).
Take read_any_take(const std::string& path, const ValidateOptions& options = {});

// --- smd-library/1 ----------------------------------------------------------------------------
Library parse_library(std::string_view text, const std::string& source);
Library read_library(const std::string& path);
std::string format_library(const Library& library);
void write_library(const Library& library, const std::string& path);

// --- smd-actions/1 ----------------------------------------------------------------------------
ActionList parse_actions(std::string_view text, const std::string& source);
ActionList read_actions(const std::string& path);
std::string format_actions(const ActionList& actions);
void write_actions(const ActionList& actions, const std::string& path);

} // namespace smd
