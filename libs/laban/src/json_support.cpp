// JSON helpers of libs/laban (json_support.hpp): located parse errors.
#include "json_support.hpp"

#include <algorithm>
#include <sstream>

namespace smd::laban::detail {

Location at(const std::string& source, const std::string& where) {
    Location l;
    l.file = source;
    l.where = where;
    return l;
}

nlohmann::json parse_json(std::string_view text, const std::string& source) {
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
        std::string message = e.what();
        const std::size_t colon = message.rfind(": ");
        if (colon != std::string::npos) message = message.substr(colon + 2);
        const Location l = text_location(source, text, e.byte > 0 ? e.byte - 1 : 0);
        throw Error(l, "invalid JSON: " + message);
    }
}

void fail(const std::string& where, const std::string& message) {
    Location location;
    location.where = where;
    throw Error(location, message);
}

std::string num(double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
}

} // namespace smd::laban::detail
