// Located documents of the small laban files (located_json.hpp): built by the reading layer's
// lexer, errors at the line and column of a value.

#include "located_json.hpp"

#include <smd/error.hpp>

#include <cstddef>

namespace smd::laban::detail {

LocatedJson::LocatedJson(std::string_view text, const std::string& source)
    : m_document(json::parse_located_as<nlohmann::json>(text, source)), m_context(m_document),
      m_root(m_document.root), m_source(m_document.source) {}

void LocatedJson::fail_at(const nlohmann::json& value, const std::string& where, const std::string& message) const {
    m_context.fail_at_node(&value, where, message);
}

const nlohmann::json* find(const nlohmann::json& object, const std::string& name) {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(name);
    return it == object.end() ? nullptr : &*it;
}

const nlohmann::json& value_at(const nlohmann::json& from, std::string_view path) {
    const nlohmann::json* at = &from;
    while (!path.empty()) {
        const std::size_t dot = path.find('.');
        std::string_view step = path.substr(0, dot);
        path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
        step = step.substr(0, step.find(' '));
        const std::size_t bracket = step.find('[');
        const std::string_view name = step.substr(0, bracket);
        if (!name.empty()) {
            const nlohmann::json* member = find(*at, std::string(name));
            if (!member) return *at;
            at = member;
        }
        for (std::size_t open = bracket; open != std::string_view::npos; open = step.find('[', open + 1)) {
            std::size_t index = 0;
            std::size_t k = open + 1;
            for (; k < step.size() && step[k] >= '0' && step[k] <= '9'; ++k)
                index = index * 10 + static_cast<std::size_t>(step[k] - '0');
            if (k == open + 1 || !at->is_array() || index >= at->size()) return *at;
            at = &(*at)[index];
        }
    }
    return *at;
}

} // namespace smd::laban::detail
