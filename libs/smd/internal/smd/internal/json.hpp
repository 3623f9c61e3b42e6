#pragma once
// The reading layer's documents (docs/reading.md): JSON texts built into nlohmann values by the one
// lexer (json_reader.hpp), typed access that names the place, and the writers' number and layout
// rules. Internal to the libraries (smd::internal): nothing public includes it (DESIGN §2).

#include <smd/effort.hpp>
#include <smd/error.hpp>
#include <smd/internal/json_reader.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace smd::json {

// Insertion-ordered, so unknown members are written back in the order the file had them.
using Json = nlohmann::ordered_json;

// Where each value of a built document starts in its text, by the address of its node. The root
// is not in the map (its address changes when the document moves): its offset is `root`.
struct Offsets {
    std::unordered_map<const void*, std::size_t> of;
    std::size_t root = 0;
};

// Builds the value the reader is at (any kind) into a J (nlohmann::json or ordered_json), without
// recursion; numbers keep nlohmann's kinds (unsigned, integer, float), a repeated key keeps its last
// value. Errors are the reader's (located, bounded by its Limits).
template <class J>
J build(Reader& reader) {
    J root;
    std::vector<J*> open; // containers not yet closed, innermost last
    auto read_into = [&](J& slot) {
        switch (reader.peek()) {
        case Kind::object:
            reader.begin_object();
            slot = J::object();
            open.push_back(&slot);
            break;
        case Kind::array:
            reader.begin_array();
            slot = J::array();
            open.push_back(&slot);
            break;
        case Kind::string: slot = std::string(reader.string()); break;
        case Kind::number: {
            const NumberToken token = reader.number_token();
            if (token.integral && token.is_uint64)
                slot = token.uint64;
            else if (token.integral && token.is_int64)
                slot = token.int64;
            else
                slot = token.value;
            break;
        }
        case Kind::boolean: slot = reader.boolean(); break;
        case Kind::null:
            reader.null();
            slot = nullptr;
            break;
        }
    };
    read_into(root);
    std::string_view key;
    while (!open.empty()) {
        J& container = *open.back();
        if (container.is_array()) {
            if (!reader.next_element()) {
                open.pop_back();
                continue;
            }
            container.push_back(J());
            read_into(container.back());
        } else {
            if (!reader.next_member(key)) {
                open.pop_back();
                continue;
            }
            read_into(container[std::string(key)]);
        }
    }
    return root;
}

// A document with the place of each of its values, for readers whose type and range errors name
// the line and column (Context below). `text` must outlive it.
template <class J>
struct BasicDocument {
    J root;
    Offsets offsets;
    std::string_view text;
    std::string source;
    std::optional<std::size_t> line; // JSON Lines: the file line that `text` is
};
using Document = BasicDocument<Json>;

// Builds the tree, then walks the text once more over the finished tree to record each value's
// offset at its final address: while a tree is built, an ordered_json object's members (a vector of
// pair<const std::string, Json>, not nothrow-movable) are copied to new addresses whenever it grows.
template <class J>
BasicDocument<J> parse_located_as(std::string_view text, const std::string& source,
                                  std::optional<std::size_t> line = {}, Limits limits = Limits{kMaxDepth}) {
    check_document_size(text, source, limits);
    BasicDocument<J> document;
    {
        Reader reader(text, source, line, limits);
        document.root = build<J>(reader);
        reader.finish();
    }
    document.text = text;
    document.source = source;
    document.line = line;

    Reader reader(text, source, line, limits);
    struct Open {
        J* node;
        std::size_t index;
    };
    std::vector<Open> open; // containers being walked, innermost last (no recursion)
    // `node` is the tree's value for the text's value, or nullptr where the tree keeps none of it
    // (an earlier value of a repeated key of another kind): that one is skipped.
    auto visit = [&](J* node) {
        const Kind kind = reader.peek();
        const bool object = kind == Kind::object;
        const bool array = kind == Kind::array;
        if (node != nullptr && ((object && !node->is_object()) || (array && !node->is_array()))) node = nullptr;
        if (node == &document.root)
            document.offsets.root = reader.offset();
        else if (node != nullptr)
            document.offsets.of[node] = reader.offset();
        if (node == nullptr || !(object || array)) {
            reader.skip();
            return;
        }
        if (object)
            reader.begin_object();
        else
            reader.begin_array();
        open.push_back({node, 0});
    };
    visit(&document.root);
    std::string_view key;
    while (!open.empty()) {
        J& container = *open.back().node;
        if (container.is_array()) {
            if (!reader.next_element()) {
                open.pop_back();
                continue;
            }
            const std::size_t index = open.back().index++;
            visit(index < container.size() ? &container[index] : nullptr);
        } else {
            if (!reader.next_member(key)) {
                open.pop_back();
                continue;
            }
            const auto member = container.find(std::string(key));
            visit(member == container.end() ? nullptr : &*member);
        }
    }
    return document;
}

inline Document parse_located(std::string_view text, const std::string& source, std::optional<std::size_t> line = {},
                              Limits limits = Limits{kMaxDepth}) {
    return parse_located_as<Json>(text, source, line, limits);
}

// Parses one JSON document or throws Error{source, line, column}. `line`, when given, is the line of
// the file that `text` is (JSON Lines): it replaces the line inside `text`.
Json parse_document(std::string_view text, const std::string& source, std::optional<std::size_t> line = {});

// The top-level "format" string of a document (of its first value for JSON Lines), read without
// building the document; nullopt when there is none or the text is not JSON.
std::optional<std::string> declared_format(std::string_view text);

// Names one document (and possibly one line of it) in errors.
// With a Document, errors about a value of it (fail_at, and every typed getter below) also carry its
// line and column.
class Context {
public:
    explicit Context(std::string source, std::optional<std::size_t> line = {})
        : m_source(std::move(source)), m_line(line) {}
    template <class J>
    explicit Context(const BasicDocument<J>& document)
        : m_source(document.source), m_line(document.line), m_offsets(&document.offsets), m_text(document.text),
          m_root(&document.root) {}
    [[noreturn]] void fail(const std::string& where, const std::string& message) const;
    // Located at `value` when it is a value of the Context's document.
    [[noreturn]] void fail_at(const Json& value, const std::string& where, const std::string& message) const {
        fail_at_node(&value, where, message);
    }
    // The same for a node of any document type (BasicDocument<nlohmann::json>).
    [[noreturn]] void fail_at_node(const void* node, const std::string& where, const std::string& message) const;
    const std::string& source() const noexcept { return m_source; }

private:
    std::string m_source;
    std::optional<std::size_t> m_line;
    const Offsets* m_offsets = nullptr;
    std::string_view m_text;
    const void* m_root = nullptr;
};

// "member 'key'" inside `where` ("" → top level).
std::string member_where(const std::string& where, std::string_view key);
// "tracks[3]" or "tracks[3] 'left'".
std::string indexed(std::string_view array, std::size_t index, const std::string& name = {});

// Checks that the document is an object whose "format" is `expected` (e.g. "smd-take/1").
void check_format(const Json& doc, const Context& ctx, std::string_view expected);

const Json& expect_object(const Json& value, const Context& ctx, const std::string& where);
const Json& expect_array(const Json& value, const Context& ctx, const std::string& where);
// Member of an object, or nullptr.
const Json* find(const Json& object, std::string_view key);
// Member of an object, or error "missing member 'key'" at `where`.
const Json& require(const Json& object, std::string_view key, const Context& ctx, const std::string& where);

// Typed values; `where` names the value itself.
std::string get_string(const Json& value, const Context& ctx, const std::string& where);
std::string get_nonempty_string(const Json& value, const Context& ctx, const std::string& where);
double get_number(const Json& value, const Context& ctx, const std::string& where);
double get_finite(const Json& value, const Context& ctx, const std::string& where);
bool get_bool(const Json& value, const Context& ctx, const std::string& where);
std::size_t get_index(const Json& value, const Context& ctx, const std::string& where); // integer ≥ 0
int get_small_int(const Json& value, const Context& ctx, const std::string& where);     // 0 ≤ n ≤ INT_MAX

// Optional members: the value when present (typed as above), else `fallback`.
std::string optional_string(const Json& object, std::string_view key, const Context& ctx, const std::string& where,
                            const std::string& fallback = {});
bool optional_bool(const Json& object, std::string_view key, const Context& ctx, const std::string& where,
                   bool fallback = false);

// Members of `object` not in `known`, as compact JSON object text ("" when none).
std::string collect_extras(const Json& object, std::initializer_list<std::string_view> known);
// Error "unknown member 'x'" for the first member not in `known` (objects with nowhere to keep them).
void reject_unknown(const Json& object, std::initializer_list<std::string_view> known, const Context& ctx,
                    const std::string& where);

// An Effort object {"space"?, "time"?, "weight"?, "flow"?}: each a finite number in [-1, 1], no
// other member; errors at `where`. The one reading of Efforts in files (action lists, scene extras).
Effort read_effort(const Json& value, const Context& ctx, const std::string& where);

// --- writing ---------------------------------------------------------------------------------
// Shortest text that reads back as exactly `value` ("90", "0.011111111111111112", "-0.0", "1e-05");
// "null" for NaN and infinities, which JSON cannot carry.
std::string number(double value);
// JSON string literal; invalid UTF-8 is replaced by U+FFFD rather than failing.
std::string quote(std::string_view text);
// Adds the members of `extra_json` (a JSON object text, "" = none) to `object`, skipping keys it
// already has. Throws Error naming `where` when the text is not a JSON object.
void merge_extras(Json& object, const std::string& extra_json, const std::string& where);
// Parses `extra_json` for a writer ("" → empty object); throws Error naming `where`.
Json parse_extras(const std::string& extra_json, const std::string& where);
// Human-readable layout: containers of scalars (and objects one level deeper) on one line, the rest
// expanded one member a line, indented by two spaces. `expand` forces the outer level open.
std::string pretty(const Json& value, std::size_t indent = 0, bool expand = false);
// An Effort as the object read_effort reads (absent factors left out).
Json effort_json(const Effort& effort);
// One value as compact JSON, numbers as by number().
std::string compact(const Json& value);

} // namespace smd::json
