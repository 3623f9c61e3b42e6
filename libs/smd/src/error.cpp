// smd::Error: the located exception every library throws for bad input and I/O (DESIGN §6.7).
#include <smd/error.hpp>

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

} // namespace smd
