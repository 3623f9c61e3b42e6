#pragma once
// The one exception type of the project: bad input and I/O failures, located.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace smd {

// Where in an input the problem is. Every field is optional; what() joins those that are set:
// "take.smd.json: line 3: track 'left', sample 12: time does not increase (0.5 after 0.6)".
struct Location {
    std::string file;                  // path as the user gave it, "-" / "<stdin>" for a pipe
    std::optional<std::size_t> line;   // 1-based line (JSON parse errors, JSON Lines records)
    std::optional<std::size_t> column; // 1-based column
    std::string where;                 // a path inside the document: "track 'left', sample 12"
    std::string pointer = {};          // JSON pointer of the value when known: "/tracks/0/samples/12"
                                       // (shown only when `where` is empty)
};

class Error : public std::runtime_error {
public:
    Error(Location location, const std::string& message);
    explicit Error(const std::string& message) : Error(Location{}, message) {}

    const Location& location() const noexcept { return m_location; }
    // The message without the location prefix.
    const std::string& message() const noexcept { return m_message; }

private:
    Location m_location;
    std::string m_message;
};

// "file: line 3, column 7: where: " (only the parts that are set), used by Error::what().
std::string format_location(const Location& location);

// The Location of byte `offset` (0-based; clamped to the text) of `text`: 1-based line and column
// in `source`. For the JSON readers' syntax errors.
Location text_location(const std::string& source, std::string_view text, std::size_t offset);

// Runs `work`; an Error it throws without a file is thrown again naming `file`, for calls that check
// a document they did not read themselves (a script's actions against a library, a list against a take).
template <class Work>
auto within_file(const std::string& file, Work&& work) -> decltype(work()) {
    try {
        return work();
    } catch (const Error& e) {
        if (!e.location().file.empty()) throw;
        Location location = e.location();
        location.file = file;
        throw Error(location, e.message());
    }
}

} // namespace smd
