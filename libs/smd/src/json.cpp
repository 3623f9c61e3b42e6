// JSON plumbing shared by the readers and writers of docs/formats.md's formats: documents built by the
// one lexer (json_reader.hpp) with located errors, typed member access that names the place,
// unknown members kept verbatim, and the writers' number and layout rules.
#include <smd/internal/json.hpp>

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
    ctx.fail_at(value, where, std::string("expected ") + expected + ", got " + type_name(value));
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

Json parse_document(std::string_view text, const std::string& source, std::optional<std::size_t> line) {
    check_document_size(text, source, Limits{kMaxDepth});
    Reader reader(text, source, line, Limits{kMaxDepth});
    Json doc = build<Json>(reader);
    reader.finish();
    return doc;
}

std::optional<std::string> declared_format(std::string_view text) {
    try {
        Reader reader(text, std::string(), {}, Limits{kMaxDepth});
        reader.begin_object();
        std::string_view key;
        while (reader.next_member(key)) {
            if (key == "format") {
                if (reader.peek() != Kind::string) return std::nullopt;
                return std::string(reader.string());
            }
            reader.skip();
        }
    } catch (const Error&) {
    }
    return std::nullopt;
}

void Context::fail(const std::string& where, const std::string& message) const {
    throw Error(Location{m_source, m_line, {}, where}, message);
}

void Context::fail_at_node(const void* node, const std::string& where, const std::string& message) const {
    if (m_offsets) {
        std::optional<std::size_t> offset;
        if (node == m_root) {
            offset = m_offsets->root;
        } else if (const auto it = m_offsets->of.find(node); it != m_offsets->of.end()) {
            offset = it->second;
        }
        if (offset) {
            Location at = text_location(m_source, m_text, *offset);
            if (m_line) at.line = *m_line + (*at.line - 1);
            at.where = where;
            throw Error(std::move(at), message);
        }
    }
    fail(where, message);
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
        ctx.fail_at(doc, "",
                    "expected a JSON object with \"format\": \"" + std::string(expected) + "\", got " + type_name(doc));
    const Json* format = find(doc, "format");
    if (!format) ctx.fail_at(doc, "", "missing member 'format'");
    if (!format->is_string()) wrong_type(*format, ctx, "member 'format'", "a string");
    const std::string& declared = format->get_ref<const std::string&>();
    if (declared == expected) return;
    const std::string family(expected.substr(0, expected.find('/') + 1));
    if (declared.rfind(family, 0) == 0)
        ctx.fail_at(*format, "", "unknown format version '" + declared + "' (this build reads " + std::string(expected) + ")");
    ctx.fail_at(*format, "", "format is '" + declared + "', expected " + std::string(expected));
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
    if (!value) ctx.fail_at(object, where, "missing member '" + std::string(key) + "'");
    return *value;
}

std::string get_string(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_string()) wrong_type(value, ctx, where, "a string");
    return value.get<std::string>();
}

std::string get_nonempty_string(const Json& value, const Context& ctx, const std::string& where) {
    std::string text = get_string(value, ctx, where);
    if (text.empty()) ctx.fail_at(value, where, "must not be empty");
    return text;
}

double get_number(const Json& value, const Context& ctx, const std::string& where) {
    if (!value.is_number()) wrong_type(value, ctx, where, "a number");
    return value.get<double>();
}

double get_finite(const Json& value, const Context& ctx, const std::string& where) {
    const double number_value = get_number(value, ctx, where);
    if (!std::isfinite(number_value)) ctx.fail_at(value, where, "non-finite value");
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
        ctx.fail_at(value, where, "expected a non-negative integer, got " + std::to_string(signed_value));
    }
    wrong_type(value, ctx, where, "a non-negative integer");
}

int get_small_int(const Json& value, const Context& ctx, const std::string& where) {
    const std::size_t index = get_index(value, ctx, where);
    if (index > static_cast<std::size_t>(INT_MAX))
        ctx.fail_at(value, where, "integer " + std::to_string(index) + " is too large");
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
        if (!contains(known, key)) ctx.fail_at(value, where, "unknown member '" + key + "'");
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
    // Plain printable ASCII (names, ids, most paths) needs no escaping: written as is. Anything else
    // goes through nlohmann's serializer, whose escapes and U+FFFD replacement the files always had.
    const bool plain = std::all_of(text.begin(), text.end(), [](char c) {
        const auto byte = static_cast<unsigned char>(c);
        return byte >= 0x20 && byte < 0x7F && c != '"' && c != '\\';
    });
    if (plain) {
        std::string out;
        out.reserve(text.size() + 2);
        out += '"';
        out += text;
        out += '"';
        return out;
    }
    return Json(std::string(text)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json parse_extras(const std::string& extra_json, const std::string& where) {
    if (extra_json.empty()) return Json::object();
    Json extras;
    try {
        extras = parse_document(extra_json, std::string());
    } catch (const Error&) {
        extras = nullptr;
    }
    if (!extras.is_object())
        throw Error(Location{{}, {}, {}, where}, "extra_json is not a JSON object: " + extra_json.substr(0, 60));
    return extras;
}

void merge_extras(Json& object, const std::string& extra_json, const std::string& where) {
    const Json extras = parse_extras(extra_json, where);
    for (const auto& [key, value] : extras.items())
        if (!object.contains(key)) object[key] = value;
}

namespace {

std::optional<double> effort_value(const Json& effort, std::string_view key, const Context& ctx,
                                   const std::string& where) {
    const Json* value = find(effort, key);
    if (!value) return std::nullopt;
    const std::string at = member_where(where, key);
    const double x = get_finite(*value, ctx, at);
    if (x < -1.0 || x > 1.0) ctx.fail(at, "effort value " + number(x) + " is outside [-1, 1]");
    return x;
}

} // namespace

Effort read_effort(const Json& value, const Context& ctx, const std::string& where) {
    expect_object(value, ctx, where);
    reject_unknown(value, {"space", "time", "weight", "flow"}, ctx, where);
    Effort e;
    e.space = effort_value(value, "space", ctx, where);
    e.time = effort_value(value, "time", ctx, where);
    e.weight = effort_value(value, "weight", ctx, where);
    e.flow = effort_value(value, "flow", ctx, where);
    return e;
}

Json effort_json(const Effort& effort) {
    Json out = Json::object();
    if (effort.space) out["space"] = *effort.space;
    if (effort.time) out["time"] = *effort.time;
    if (effort.weight) out["weight"] = *effort.weight;
    if (effort.flow) out["flow"] = *effort.flow;
    return out;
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
