// Located JSON syntax errors for the animation layer's formats (json_parse.hpp).

#include "json_parse.hpp"


namespace smd::animation::detail {

Location json_location(std::string_view text, const std::string& source, std::size_t byte) {
    return text_location(source, text, byte > 0 ? byte - 1 : 0);
}

nlohmann::json parse_json(std::string_view text, const std::string& source) {
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
        std::string message = e.what();
        const std::size_t colon = message.rfind(": ");
        if (colon != std::string::npos) message = message.substr(colon + 2);
        throw Error(json_location(text, source, e.byte), "invalid JSON: " + message);
    }
}

} // namespace smd::animation::detail
