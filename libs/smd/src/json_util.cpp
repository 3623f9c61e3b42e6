// JSON plumbing shared by the readers and writers of DESIGN §4's formats: parsing with located
// errors (line and column from nlohmann's byte offset), typed member access that names the place,
// unknown members kept verbatim, and the writers' number and layout rules.
#include "json_util.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

namespace smd::json {

namespace {

struct LineColumn {
    std::size_t line = 1;
    std::size_t column = 1;
};

// nlohmann reports the number of characters read, i.e. the 1-based offset of the last one.
LineColumn line_column(std::string_view text, std::size_t chars_read) {
    const std::size_t offset = std::min(chars_read == 0 ? 0 : chars_read - 1, text.size());
    LineColumn at;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++at.line;
            line_start = i + 1;
        }
    }
    at.column = offset - line_start + 1;
    return at;
}

// "[json.exception.parse_error.101] parse error at line 1, column 10: syntax error while parsing
// value - invalid literal; last read: '...'" → "syntax error while parsing value - invalid literal".
std::string short_message(const std::string& what) {
    std::string message = what;
    if (const auto bracket = message.find("] ");
        message.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos)
        message.erase(0, bracket + 2);
    if (message.rfind("parse error", 0) == 0) {
        if (const auto colon = message.find(": "); colon != std::string::npos) message.erase(0, colon + 2);
    }
    if (const auto last_read = message.find("; last read:"); last_read != std::string::npos) message.erase(last_read);
    return message;
}

// Builds the document through nlohmann's own DOM builder, but keeps the position of a failure, which
// the plain parse() loses for number overflow (out_of_range.406), and bounds the nesting depth.
class LocatingSax {
public:
    explicit LocatingSax(Json& root) : m_dom(root, false) {}

    bool null() { return m_dom.null(); }
    bool boolean(bool value) { return m_dom.boolean(value); }
    bool number_integer(Json::number_integer_t value) { return m_dom.number_integer(value); }
    bool number_unsigned(Json::number_unsigned_t value) { return m_dom.number_unsigned(value); }
    bool number_float(Json::number_float_t value, const std::string& text) { return m_dom.number_float(value, text); }
    bool string(std::string& value) { return m_dom.string(value); }
    bool binary(Json::binary_t& value) { return m_dom.binary(value); }
    bool start_object(std::size_t size) { return enter() && m_dom.start_object(size); }
    bool key(std::string& value) { return m_dom.key(value); }
    bool end_object() { return leave() && m_dom.end_object(); }
    bool start_array(std::size_t size) { return enter() && m_dom.start_array(size); }
    bool end_array() { return leave() && m_dom.end_array(); }

    template <class Exception>
    bool parse_error(std::size_t position, const std::string& token, const Exception& exception) {
        m_failed = true;
        m_position = position;
        if (exception.id == 406) { // number overflow: the token is the number
            m_message = "non-finite number '" + token + "'";
            m_token_length = token.size();
        } else {
            m_message = short_message(exception.what());
        }
        return false;
    }

    bool failed() const noexcept { return m_failed; }
    bool too_deep() const noexcept { return m_too_deep; }
    std::size_t position() const noexcept { return m_position; }
    std::size_t token_length() const noexcept { return m_token_length; }
    const std::string& message() const noexcept { return m_message; }

private:
    bool enter() {
        if (++m_depth <= kMaxDepth) return true;
        m_too_deep = true;
        return false;
    }
    bool leave() {
        --m_depth;
        return true;
    }

    nlohmann::detail::json_sax_dom_parser<Json> m_dom;
    std::size_t m_depth = 0;
    bool m_failed = false;
    bool m_too_deep = false;
    std::size_t m_position = 0;
    std::size_t m_token_length = 0;
    std::string m_message;
};

// Stops at the top-level "format" string.
class FormatSax {
public:
    bool null() { return scalar(); }
    bool boolean(bool) { return scalar(); }
    bool number_integer(Json::number_integer_t) { return scalar(); }
    bool number_unsigned(Json::number_unsigned_t) { return scalar(); }
    bool number_float(Json::number_float_t, const std::string&) { return scalar(); }
    bool string(std::string& value) {
        if (m_depth == 1 && m_at_format) {
            m_format = value;
            return false;
        }
        return scalar();
    }
    bool binary(Json::binary_t&) { return scalar(); }
    bool start_object(std::size_t) {
        m_at_format = false;
        return ++m_depth <= kMaxDepth;
    }
    bool key(std::string& value) {
        if (m_depth == 1) m_at_format = value == "format";
        return true;
    }
    bool end_object() { return leave(); }
    bool start_array(std::size_t) {
        if (m_depth == 0) return false; // a top-level array declares nothing
        m_at_format = false;
        return ++m_depth <= kMaxDepth;
    }
    bool end_array() { return leave(); }
    template <class Exception>
    bool parse_error(std::size_t, const std::string&, const Exception&) {
        return false;
    }

    const std::optional<std::string>& format() const noexcept { return m_format; }

private:
    bool scalar() {
        m_at_format = false;
        return m_depth > 0;
    }
    bool leave() {
        --m_depth;
        m_at_format = false;
        return m_depth > 0; // the first value is over
    }

    std::size_t m_depth = 0;
    bool m_at_format = false;
    std::optional<std::string> m_format;
};

std::string type_name(const Json& value) {
    if (value.is_null()) return "null";
    if (value.is_boolean()) return "a boolean";
    if (value.is_number()) return "a number";
    if (value.is_string()) return "a string";
    if (value.is_array()) return "an array";
    if (value.is_object()) return "an object";
    return "a value";
}

[[noreturn]] void wrong_type(const Json& value, const Context& ctx, const std::string& where, const char* expected) {
    ctx.fail(where, std::string("expected ") + expected + ", got " + type_name(value));
}

bool contains(std::initializer_list<std::string_view> list, std::string_view key) {
    return std::find(list.begin(), list.end(), key) != list.end();
}

std::size_t depth_of(const Json& value) {
    if (!value.is_structured()) return 0;
    std::size_t deepest = 0;
    for (const auto& child : value)
        deepest = std::max(deepest, depth_of(child));
    return deepest + 1;
}

std::string scalar_text(const Json& value) {
    if (value.is_number_float()) return number(value.get<double>());
    return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void append_inline(std::string& out, const Json& value) {
    if (value.is_object()) {
        out += '{';
        bool first = true;
        for (const auto& [key, child] : value.items()) {
            if (!first) out += ", ";
            first = false;
            out += quote(key);
            out += ": ";
            append_inline(out, child);
        }
        out += '}';
    } else if (value.is_array()) {
        out += '[';
        bool first = true;
        for (const auto& child : value) {
            if (!first) out += ", ";
            first = false;
            append_inline(out, child);
        }
        out += ']';
    } else {
        out += scalar_text(value);
    }
}

constexpr std::size_t kLineWidth = 100;

} // namespace

std::optional<ParseFailure> try_parse(std::string_view text, Json& out) {
    out = Json();
    LocatingSax sax(out);
    const bool ok = Json::sax_parse(text.data(), text.data() + text.size(), &sax);
    if (ok && !sax.failed() && !sax.too_deep()) return std::nullopt;
    ParseFailure failure;
    if (sax.too_deep()) {
        failure.message = "nesting deeper than " + std::to_string(kMaxDepth) + " levels";
        failure.positioned = false;
        out = Json();
        return failure;
    }
    const LineColumn at = line_column(text, sax.position());
    failure.line = at.line;
    failure.column = at.column;
    if (sax.token_length() > 0 && at.column > sax.token_length()) failure.column = at.column - sax.token_length() + 1;
    failure.message = sax.message();
    out = Json();
    return failure;
}

Json parse_document(std::string_view text, const std::string& source, std::optional<std::size_t> line) {
    Json doc;
    if (auto failure = try_parse(text, doc)) {
        Location location{source, line, {}, {}};
        if (failure->positioned) {
            if (!line) location.line = failure->line;
            location.column = failure->column;
        }
        throw Error(std::move(location), failure->message);
    }
    return doc;
}

std::optional<std::string> declared_format(std::string_view text) {
    FormatSax sax;
    Json::sax_parse(text.data(), text.data() + text.size(), &sax, nlohmann::detail::input_format_t::json, false);
    return sax.format();
}

void Context::fail(const std::string& where, const std::string& message) const {
    throw Error(Location{m_source, m_line, {}, where}, message);
}

std::string member_where(const std::string& where, std::string_view key) {
    std::string out = where;
    if (!out.empty()) out += ", ";
    out += "member '";
    out += key;
    out += '\'';
    return out;
}

std::string indexed(std::string_view array, std::size_t index, const std::string& name) {
    std::string out(array);
    out += '[' + std::to_string(index) + ']';
    if (!name.empty()) out += " '" + name + "'";
    return out;
}

void check_format(const Json& doc, const Context& ctx, std::string_view expected) {
    if (!doc.is_object())
        ctx.fail("",
                 "expected a JSON object with \"format\": \"" + std::string(expected) + "\", got " + type_name(doc));
    const Json* format = find(doc, "format");
    if (!format) ctx.fail("", "missing member 'format'");
    if (!format->is_string()) wrong_type(*format, ctx, "member 'format'", "a string");
    const std::string& declared = format->get_ref<const std::string&>();
    if (declared == expected) return;
    const std::string family(expected.substr(0, expected.find('/') + 1));
    if (declared.rfind(family, 0) == 0)
        ctx.fail("", "unknown format version '" + declared + "' (this build reads " + std::string(expected) + ")");
    ctx.fail("", "format is '" + declared + "', expected " + std::string(expected));
}

const Json& expect_object(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_object()) wrong_type(value, ctx, where, "an object");
    return value;
}

const Json& expect_array(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_array()) wrong_type(value, ctx, where, "an array");
    return value;
}

const Json* find(const Json& object, std::string_view key) {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(std::string(key));
    return it == object.end() ? nullptr : &*it;
}

const Json& require(const Json& object, std::string_view key, const Context& ctx, const std::string& where) {
    const Json* value = find(object, key);
    if (!value) ctx.fail(where, "missing member '" + std::string(key) + "'");
    return *value;
}

std::string get_string(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_string()) wrong_type(value, ctx, where, "a string");
    return value.get<std::string>();
}

std::string get_nonempty_string(const Json& value, const Context& ctx, const std::string& where) {
    std::string text = get_string(value, ctx, where);
    if (text.empty()) ctx.fail(where, "must not be empty");
    return text;
}

double get_number(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_number()) wrong_type(value, ctx, where, "a number");
    return value.get<double>();
}

double get_finite(const Json& value, const Context& ctx, const std::string& where) {
    const double number_value = get_number(value, ctx, where);
    if (!std::isfinite(number_value)) ctx.fail(where, "non-finite value");
    return number_value;
}

bool get_bool(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_boolean()) wrong_type(value, ctx, where, "true or false");
    return value.get<bool>();
}

std::size_t get_index(const Json& value, const Context& ctx, const std::string& where) {
    if (value.is_number_unsigned()) return static_cast<std::size_t>(value.get<std::uint64_t>());
    if (value.is_number_integer()) {
        const auto signed_value = value.get<std::int64_t>();
        if (signed_value >= 0) return static_cast<std::size_t>(signed_value);
        ctx.fail(where, "expected a non-negative integer, got " + std::to_string(signed_value));
    }
    wrong_type(value, ctx, where, "a non-negative integer");
}

int get_small_int(const Json& value, const Context& ctx, const std::string& where) {
    const std::size_t index = get_index(value, ctx, where);
    if (index > static_cast<std::size_t>(INT_MAX))
        ctx.fail(where, "integer " + std::to_string(index) + " is too large");
    return static_cast<int>(index);
}

std::string optional_string(const Json& object, std::string_view key, const Context& ctx, const std::string& where,
                            const std::string& fallback) {
    const Json* value = find(object, key);
    return value ? get_string(*value, ctx, member_where(where, key)) : fallback;
}

bool optional_bool(const Json& object, std::string_view key, const Context& ctx, const std::string& where,
                   bool fallback) {
    const Json* value = find(object, key);
    return value ? get_bool(*value, ctx, member_where(where, key)) : fallback;
}

std::string collect_extras(const Json& object, std::initializer_list<std::string_view> known) {
    Json extras = Json::object();
    for (const auto& [key, value] : object.items())
        if (!contains(known, key)) extras[key] = value;
    return extras.empty() ? std::string() : compact(extras);
}

void reject_unknown(const Json& object, std::initializer_list<std::string_view> known, const Context& ctx,
                    const std::string& where) {
    for (const auto& [key, value] : object.items())
        if (!contains(known, key)) ctx.fail(where, "unknown member '" + key + "'");
}

std::string number(double value) {
    if (!std::isfinite(value)) return "null";
    char buffer[64];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
    std::string text(buffer, error == std::errc() ? end : buffer);
    // Integral values keep a ".0" so that they read back as floating-point numbers, the way
    // nlohmann writes them: unknown members stay byte-for-byte what they were.
    if (text.find_first_of(".en") == std::string::npos) text += ".0";
    return text;
}

std::string quote(std::string_view text) {
    return Json(std::string(text)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json parse_extras(const std::string& extra_json, const std::string& where) {
    if (extra_json.empty()) return Json::object();
    Json extras;
    if (try_parse(extra_json, extras) || !extras.is_object())
        throw Error(Location{{}, {}, {}, where}, "extra_json is not a JSON object: " + extra_json.substr(0, 60));
    return extras;
}

void merge_extras(Json& object, const std::string& extra_json, const std::string& where) {
    const Json extras = parse_extras(extra_json, where);
    for (const auto& [key, value] : extras.items())
        if (!object.contains(key)) object[key] = value;
}

std::string compact(const Json& value) {
    if (value.is_object()) {
        std::string out = "{";
        bool first = true;
        for (const auto& [key, child] : value.items()) {
            if (!first) out += ',';
            first = false;
            out += quote(key);
            out += ':';
            out += compact(child);
        }
        return out + '}';
    }
    if (value.is_array()) {
        std::string out = "[";
        bool first = true;
        for (const auto& child : value) {
            if (!first) out += ',';
            first = false;
            out += compact(child);
        }
        return out + ']';
    }
    return scalar_text(value);
}

std::string pretty(const Json& value, std::size_t indent, bool expand) {
    if (!value.is_structured()) return scalar_text(value);
    if (value.empty()) return value.is_object() ? "{}" : "[]";
    if (!expand) {
        const std::size_t depth = depth_of(value);
        // Objects of scalars (and of small containers) stay on one line, so does an array of
        // scalars; an array of objects gets one object a line, however short.
        const bool holds_objects =
            value.is_array() && std::any_of(value.begin(), value.end(), [](const Json& v) { return v.is_object(); });
        if (depth <= 2 && !holds_objects) {
            std::string line;
            append_inline(line, value);
            if (depth == 1 || value.is_object() || indent + line.size() <= kLineWidth) return line;
        }
    }
    const std::string inner(indent + 2, ' ');
    std::string out = value.is_object() ? "{\n" : "[\n";
    bool first = true;
    if (value.is_object()) {
        for (const auto& [key, child] : value.items()) {
            if (!first) out += ",\n";
            first = false;
            out += inner + quote(key) + ": " + pretty(child, indent + 2);
        }
    } else {
        for (const auto& child : value) {
            if (!first) out += ",\n";
            first = false;
            out += inner + pretty(child, indent + 2);
        }
    }
    out += '\n' + std::string(indent, ' ') + (value.is_object() ? '}' : ']');
    return out;
}

} // namespace smd::json
