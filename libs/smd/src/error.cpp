// smd::Error: the located exception every library throws for bad input and I/O (DESIGN §6.7).
#include <smd/error.hpp>

#include <algorithm>

namespace smd {

std::string format_location(const Location& location) {
    std::string out;
    auto append = [&out](const std::string& part) {
        if (!out.empty()) out += ": ";
        out += part;
    };
    if (!location.file.empty()) out = location.file;
    if (location.line) {
        std::string part = "line " + std::to_string(*location.line);
        if (location.column) part += ", column " + std::to_string(*location.column);
        append(part);
    }
    if (!location.where.empty()) append(location.where);
    return out;
}

namespace {
std::string compose(const Location& location, const std::string& message) {
    const std::string prefix = format_location(location);
    return prefix.empty() ? message : prefix + ": " + message;
}
} // namespace

Error::Error(Location location, const std::string& message)
    : std::runtime_error(compose(location, message)), m_location(std::move(location)), m_message(message) {}

Location text_location(const std::string& source, std::string_view text, std::size_t offset) {
    Location at;
    at.file = source;
    const std::size_t end = std::min(offset, text.size());
    std::size_t line = 1, line_start = 0;
    for (std::size_t i = 0; i < end; ++i)
        if (text[i] == '\n') {
            ++line;
            line_start = i + 1;
        }
    at.line = line;
    at.column = end - line_start + 1;
    return at;
}

} // namespace smd
