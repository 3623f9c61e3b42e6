#pragma once
// The one JSON lexer of the project (docs/reading.md): a pull reader over a text held in memory that
// every reader uses, directly for bulk data (take samples, stream records, HMM sequences) and through
// the DOM that json.hpp builds with it for the small formats. It never recurses, bounds nesting and
// string sizes, and locates every error by file, line, column and JSON pointer.
//
// Internal to the libraries (linked as smd::internal, never installed): no public header includes it.

#include <smd/error.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::json {

// Deeper documents are refused: nothing we read nests beyond a handful of levels, and writers of
// kept user extras (which recurse on what they keep verbatim) must not be driven deeper.
inline constexpr std::size_t kMaxDepth = 128;

// What the input may ask of a reader.
struct Limits {
    std::size_t max_depth = kMaxDepth;
    std::size_t max_string_bytes = std::size_t{16} << 20; // one string (or key), unescaped
    // A document built whole as a tree (parse_located, parse_document: libraries, action lists, rigs,
    // models; a tree costs a few times its text). Takes, captures and HMM sequences stream and are
    // bounded by the whole-file limit (smd::kMaxReadBytes) only.
    std::size_t max_document_bytes = std::size_t{256} << 20;
};

// Throws Error{source} when `text`, to be built as a tree, exceeds limits.max_document_bytes.
void check_document_size(std::string_view text, const std::string& source, const Limits& limits);

enum class Kind { null, boolean, number, string, array, object };

const char* kind_name(Kind kind) noexcept; // "null", "a boolean", "a number", ...

// A number token: its text (as written) and its value. `integral` when written without fraction or
// exponent; then `is_int64`/`is_uint64` say whether it fits those types exactly.
struct NumberToken {
    std::string_view text;
    double value = 0.0;
    bool integral = false;
    bool is_int64 = false;
    bool is_uint64 = false;
    std::int64_t int64 = 0;
    std::uint64_t uint64 = 0;
};

class Reader {
public:
    // `line`, when given, is the file line that `text` is (one JSON Lines record): locations then
    // report that line and the column inside it.
    Reader(std::string_view text, std::string source, std::optional<std::size_t> line = {}, Limits limits = {});

    // A reader that continues inside an array of `text` at `offset`, a boundary between two of its
    // elements found by the caller, as if the bracket had been read: next_element() gives the
    // element at `offset`, then the rest up to the array's end. For reading one large array on two
    // threads (take rows, take_io.cpp); locations are the text's, pointers start at the array.
    static Reader inside_array(std::string_view text, std::size_t offset, std::string source, Limits limits = {});
    // Where reading stands (past the value just read); and a jump, inside the current array, to
    // `position`, which must be what position() was on an inside_array() reader of the same text
    // at the same array's element boundary: the elements between were read by that other reader.
    std::size_t position() const noexcept { return m_pos; }
    void resume_at(std::size_t position) noexcept { m_pos = position; }

    // Kind of the next value (skipping white space); error at the end of the text or on a character
    // that starts no value.
    Kind peek();
    // Fails with "expected <kind>, got <kind>" at the next value, named by `where`, unless it is a
    // `kind`.
    void expect(Kind kind, const std::optional<std::string>& where = {});

    // Containers. begin_* consumes the opening bracket (error naming the expected kind otherwise);
    // next_* consumes a separator and returns false (consuming the closing bracket) at the end.
    void begin_object();
    bool next_member(std::string_view& key); // key valid until the next call on this reader
    void begin_array();
    bool next_element();

    // Scalars; each errors (located at the value) when the next value has another kind.
    double number();             // finite; 1e999 is an error ("non-finite number"), 1e-999 reads as 0
    NumberToken number_token();  // same checks, with the integer views
    std::string_view string();   // unescaped, valid UTF-8; valid until the next call on this reader
    bool boolean();
    void null();

    // A flat array of numbers (a sample row) read in one go into out[0..capacity): the count of
    // entries (all counted, at most `capacity` stored). At an entry that is not a number it stops and
    // reports its index and offset; the caller then fails (the reader cannot go on).
    struct RowResult {
        std::size_t count = 0;
        std::optional<std::size_t> bad_entry;
        std::size_t bad_offset = 0;
    };
    RowResult number_row(double* out, std::size_t capacity);

    // Skips one value of any kind (iteratively) and returns its text as written.
    std::string_view skip();

    // After the top-level value: only white space may follow.
    void finish();
    bool at_end(); // only white space left

    // Where the next (or the value just read) starts, as a Location with line, column and pointer.
    std::size_t offset() const noexcept { return m_value_start; }
    Location location() const { return location_at(m_value_start); }
    Location location_at(std::size_t offset) const;
    // JSON pointer (RFC 6901) of the value being read: "/tracks/0/samples/12/3"; "" at the top.
    std::string pointer() const;
    const std::string& source() const noexcept { return m_source; }
    std::string_view text() const noexcept { return m_text; }

    // Error located at the value being read; `where` (a readable path such as "track 'left',
    // sample 12") replaces the pointer in the message when given ("" shows none), the pointer stays
    // in the Location.
    [[noreturn]] void fail(const std::string& message, const std::optional<std::string>& where = {}) const;
    [[noreturn]] void fail_at(std::size_t offset, const std::string& message,
                              const std::optional<std::string>& where = {}) const;

private:
    struct Frame {
        bool array = false;
        bool first = true;
        std::size_t index = 0;   // arrays: element index
        std::string key;         // objects: current key (for pointers)
    };

    void skip_space() noexcept {
        while (m_pos < m_text.size()) {
            const char c = m_text[m_pos];
            if (c != ' ' && c != '\n' && c != '\r' && c != '\t') return;
            ++m_pos;
        }
    }
    char expect_value_start();
    void push(bool array);
    std::string_view lex_string(std::string& buffer);
    NumberToken lex_number();
    double scan_number(bool& integral);
    [[noreturn]] void wrong_kind(const char* expected);

    std::string_view m_text;
    std::string m_source;
    std::optional<std::size_t> m_line;
    Limits m_limits;
    std::size_t m_pos = 0;
    std::size_t m_value_start = 0;
    std::vector<Frame> m_stack;
    std::optional<std::size_t> m_row_entry; // inside number_row: the entry being read
    std::string m_key_buffer;
    std::string m_string_buffer;
};

} // namespace smd::json
