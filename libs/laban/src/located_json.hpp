#pragma once
// The small laban files (Laban models, smd-hmm/1 models, dataset manifests) as documents read by
// the one lexer (json_reader.hpp) with the place of every value, so that an error about a value
// found after parsing (a wrong type, a range, a validate() of the built model) still names its line
// and column. Private to libs/laban.
//
// The values are nlohmann::json (the laban readers' own type), located by the reading layer's
// json::parse_located_as and json::Context.

#include <smd/internal/json.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace smd::laban::detail {

class LocatedJson {
public:
    // Parses `text` (kept by reference: it must outlive the document); lexer errors are located.
    LocatedJson(std::string_view text, const std::string& source);
    LocatedJson(const LocatedJson&) = delete;
    LocatedJson& operator=(const LocatedJson&) = delete;

    const nlohmann::json& root() const noexcept { return m_root; }
    const std::string& source() const noexcept { return m_source; }

    // Error at the line and column of `value` (a value of this document; else only the file), with
    // `where` naming it in the message ("" shows none).
    [[noreturn]] void fail_at(const nlohmann::json& value, const std::string& where, const std::string& message) const;

private:
    json::BasicDocument<nlohmann::json> m_document;
    json::Context m_context;
    const nlohmann::json& m_root;
    const std::string& m_source;
};

// The member `name` of an object, or nullptr (also when `object` is not an object).
const nlohmann::json* find(const nlohmann::json& object, const std::string& name);

// The value that `path` names below `from`: members joined by '.', each with any array indices
// ("models[3] (Punch).trans[0]", "space.model.vars[1][2]"; text from a space to the next '.' is a
// label and is skipped). Resolves as far as the document goes and returns the deepest value found,
// `from` itself when the first step is not there. For the wheres of validate() errors.
const nlohmann::json& value_at(const nlohmann::json& from, std::string_view path);

} // namespace smd::laban::detail
