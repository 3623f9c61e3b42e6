// The pull reader of json_reader.hpp: the one JSON lexer behind every reader of the project.
// Strings without escapes are returned as views of the text (no copy), numbers go through
// std::from_chars (correctly rounded), and a location is computed only when an error needs it.
#include <smd/internal/file_text.hpp>
#include <smd/internal/json_reader.hpp>

#include <smd/file_kind.hpp>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace smd::json {

void check_document_size(std::string_view text, const std::string& source, const Limits& limits) {
    if (text.size() <= limits.max_document_bytes) return;
    throw Error(Location{source, {}, {}, {}},
                "a document of " + std::to_string(text.size()) + " bytes; one read whole is limited to " +
                    internal::format_bytes(limits.max_document_bytes));
}

const char* kind_name(Kind kind) noexcept {
    switch (kind) {
    case Kind::null: return "null";
    case Kind::boolean: return "a boolean";
    case Kind::number: return "a number";
    case Kind::string: return "a string";
    case Kind::array: return "an array";
    case Kind::object: return "an object";
    }
    return "a value";
}

namespace {

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

int hex_value(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

void append_utf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
        out += static_cast<char>(code);
    } else if (code < 0x800) {
        out += static_cast<char>(0xC0 | (code >> 6));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
        out += static_cast<char>(0xE0 | (code >> 12));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
        out += static_cast<char>(0xF0 | (code >> 18));
        out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    }
}

// Length of the valid UTF-8 sequence starting at text[i] (a byte ≥ 0x80), or 0 when it is not one
// (overlong forms, surrogates and code points past U+10FFFF are invalid, RFC 3629).
std::size_t utf8_length(std::string_view text, std::size_t i) noexcept {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned char low = 0x80;
    unsigned char high = 0xBF;
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        if (lead == 0xE0) low = 0xA0;
        if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        if (lead == 0xF0) low = 0x90;
        if (lead == 0xF4) high = 0x8F;
    } else {
        return 0;
    }
    if (i + length > text.size()) return 0;
    const unsigned char second = byte(i + 1);
    if (second < low || second > high) return 0;
    for (std::size_t k = 2; k < length; ++k)
        if ((byte(i + k) & 0xC0) != 0x80) return 0;
    return length;
}

std::uint64_t load8(const char* text) noexcept {
    std::uint64_t word = 0;
    std::memcpy(&word, text, sizeof word);
    if constexpr (std::endian::native == std::endian::big) word = __builtin_bswap64(word);
    return word;
}

// Whether the eight bytes at `text` are all ASCII digits: each byte's high nibble is 3 and adding 6
// does not carry into it.
bool eight_digits(const char* text) noexcept {
    const std::uint64_t word = load8(text);
    return (word & 0xF0F0F0F0F0F0F0F0) == 0x3030303030303030 &&
           ((word + 0x0606060606060606) & 0xF0F0F0F0F0F0F0F0) == 0x3030303030303030;
}

// The value of eight ASCII digits: pairs, then quadruples, then the whole, by multiply-and-shift.
std::uint64_t eight_digit_value(const char* text) noexcept {
    std::uint64_t word = load8(text) - 0x3030303030303030;
    word = (word * 10) + (word >> 8);                           // bytes 0,2,4,6: two-digit values
    word = (((word & 0x000000FF000000FF) * (100 + (1000000ULL << 32))) +
            (((word >> 16) & 0x000000FF000000FF) * (1 + (10000ULL << 32)))) >>
           32;
    return word;
}

std::uint32_t load4(const char* text) noexcept {
    std::uint32_t word = 0;
    std::memcpy(&word, text, sizeof word);
    if constexpr (std::endian::native == std::endian::big) word = __builtin_bswap32(word);
    return word;
}

bool four_digits(const char* text) noexcept {
    const std::uint32_t word = load4(text);
    return (word & 0xF0F0F0F0) == 0x30303030 && ((word + 0x06060606) & 0xF0F0F0F0) == 0x30303030;
}

std::uint32_t four_digit_value(const char* text) noexcept {
    std::uint32_t word = load4(text) - 0x30303030;
    word = (word * 10) + (word >> 8); // bytes 0 and 2: two-digit values
    return ((word & 0x000000FF) * 100) + ((word >> 16) & 0x000000FF);
}

std::string escape_pointer_token(std::string_view key) {
    std::string out;
    out.reserve(key.size());
    for (const char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

} // namespace

Reader::Reader(std::string_view text, std::string source, std::optional<std::size_t> line, Limits limits)
    : m_text(text), m_source(std::move(source)), m_line(line), m_limits(limits) {
    // A UTF-8 byte order mark is tolerated at the very start, as editors on some systems write one.
    if (m_text.substr(0, 3) == "\xEF\xBB\xBF") m_pos = 3;
    m_value_start = m_pos;
}

Reader Reader::inside_array(std::string_view text, std::size_t offset, std::string source, Limits limits) {
    Reader reader(text, std::move(source), {}, limits);
    reader.m_pos = std::min(offset, text.size());
    reader.m_value_start = reader.m_pos;
    reader.m_stack.emplace_back().array = true;
    return reader;
}

Location Reader::location_at(std::size_t offset) const {
    Location at;
    at.file = m_source;
    const std::size_t end = std::min(offset, m_text.size());
    std::size_t line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < end; ++i) {
        if (m_text[i] == '\n') {
            ++line;
            line_start = i + 1;
        }
    }
    at.line = m_line ? *m_line + (line - 1) : line;
    at.column = end - line_start + 1;
    at.pointer = pointer();
    return at;
}

std::string Reader::pointer() const {
    std::string out;
    for (const Frame& frame : m_stack) {
        if (frame.first) break; // the container was opened but none of its values reached yet
        out += '/';
        if (frame.array)
            out += std::to_string(frame.index);
        else
            out += escape_pointer_token(frame.key);
    }
    if (m_row_entry) out += '/' + std::to_string(*m_row_entry);
    return out;
}

void Reader::fail(const std::string& message, const std::optional<std::string>& where) const {
    fail_at(m_value_start, message, where);
}

void Reader::fail_at(std::size_t offset, const std::string& message, const std::optional<std::string>& where) const {
    Location at = location_at(offset);
    // A syntax error is about the text at a line and column; the pointer of the last value read
    // would mislead there, so it stays in the Location only.
    const bool syntax = message.rfind("syntax error", 0) == 0;
    // Not JSON from the first byte: say what the file is instead (a .glb, a BVH, binary data).
    if (syntax && m_stack.empty() && !m_source.empty() && (!m_line || *m_line == 1))
        reject_foreign_file(m_text, m_source, "JSON");
    at.where = where ? *where : syntax ? std::string() : at.pointer;
    throw Error(std::move(at), message);
}

char Reader::expect_value_start() {
    skip_space();
    m_value_start = m_pos;
    if (m_pos >= m_text.size()) fail(m_stack.empty() ? "syntax error: unexpected end of text (expected a JSON value)"
                                                  : "syntax error: unexpected end of text");
    return m_text[m_pos];
}

Kind Reader::peek() {
    const char c = expect_value_start();
    switch (c) {
    case '{': return Kind::object;
    case '[': return Kind::array;
    case '"': return Kind::string;
    case 't':
    case 'f':
    case 'n': {
        const std::string_view literal = c == 't' ? "true" : c == 'f' ? "false" : "null";
        if (m_text.compare(m_pos, literal.size(), literal) != 0) fail("syntax error: invalid literal");
        return c == 'n' ? Kind::null : Kind::boolean;
    }
    default:
        if (c == '-' || is_digit(c)) return Kind::number;
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F)
            fail("syntax error: unexpected byte 0x" + std::string(1, "0123456789abcdef"[(c >> 4) & 0xF]) +
                 std::string(1, "0123456789abcdef"[c & 0xF]));
        fail(std::string("syntax error: unexpected '") + c + "'");
    }
}

void Reader::expect(Kind kind, const std::optional<std::string>& where) {
    const Kind actual = peek();
    if (actual != kind) fail(std::string("expected ") + kind_name(kind) + ", got " + kind_name(actual), where);
}

void Reader::wrong_kind(const char* expected) {
    const Kind kind = peek();
    fail(std::string("expected ") + expected + ", got " + kind_name(kind));
}

void Reader::push(bool array) {
    if (m_stack.size() >= m_limits.max_depth)
        fail("nesting deeper than " + std::to_string(m_limits.max_depth) + " levels", "");
    ++m_pos;
    Frame& frame = m_stack.emplace_back();
    frame.array = array;
}

void Reader::begin_object() {
    if (expect_value_start() != '{') wrong_kind("an object");
    push(false);
}

void Reader::begin_array() {
    if (expect_value_start() != '[') wrong_kind("an array");
    push(true);
}

bool Reader::next_member(std::string_view& key) {
    Frame& frame = m_stack.back();
    skip_space();
    if (m_pos >= m_text.size()) fail_at(m_pos, "syntax error: unexpected end of text inside an object");
    if (m_text[m_pos] == '}' && frame.first) {
        ++m_pos;
        m_stack.pop_back();
        return false;
    }
    if (!frame.first) {
        if (m_text[m_pos] == '}') {
            ++m_pos;
            m_stack.pop_back();
            return false;
        }
        if (m_text[m_pos] != ',') fail_at(m_pos, "syntax error: expected ',' or '}' after an object member");
        ++m_pos;
        skip_space();
    }
    if (m_pos >= m_text.size() || m_text[m_pos] != '"')
        fail_at(m_pos, m_pos < m_text.size() && m_text[m_pos] == '}' ? "syntax error: trailing ',' in an object"
                                                                       : "syntax error: expected a member name in quotes");
    key = lex_string(m_key_buffer);
    skip_space();
    if (m_pos >= m_text.size() || m_text[m_pos] != ':') fail_at(m_pos, "syntax error: expected ':' after a member name");
    ++m_pos;
    Frame& current = m_stack.back();
    current.first = false;
    current.key.assign(key.data(), key.size());
    skip_space();
    m_value_start = m_pos;
    return true;
}

bool Reader::next_element() {
    Frame& frame = m_stack.back();
    skip_space();
    if (m_pos >= m_text.size()) fail_at(m_pos, "syntax error: unexpected end of text inside an array");
    if (m_text[m_pos] == ']') {
        ++m_pos;
        m_stack.pop_back();
        return false;
    }
    if (frame.first) {
        frame.first = false;
    } else {
        if (m_text[m_pos] != ',') fail_at(m_pos, "syntax error: expected ',' or ']' after an array element");
        ++m_pos;
        ++frame.index;
        skip_space();
        if (m_pos < m_text.size() && m_text[m_pos] == ']') fail_at(m_pos, "syntax error: trailing ',' in an array");
    }
    m_value_start = m_pos;
    return true;
}

std::string_view Reader::lex_string(std::string& buffer) {
    const std::size_t start = m_pos; // at the opening quote
    std::size_t i = start + 1;
    // Fast path: plain ASCII without escapes is returned as a view of the text.
    while (i < m_text.size()) {
        const auto c = static_cast<unsigned char>(m_text[i]);
        if (c == '"' || c == '\\' || c < 0x20 || c >= 0x80) break;
        ++i;
    }
    if (i < m_text.size() && m_text[i] == '"') {
        if (i - start - 1 > m_limits.max_string_bytes)
            fail_at(start, "string longer than " + std::to_string(m_limits.max_string_bytes) + " bytes");
        m_pos = i + 1;
        return m_text.substr(start + 1, i - start - 1);
    }
    buffer.assign(m_text.data() + start + 1, i - start - 1);
    while (true) {
        if (i >= m_text.size()) fail_at(start, "syntax error: unterminated string");
        if (buffer.size() > m_limits.max_string_bytes)
            fail_at(start, "string longer than " + std::to_string(m_limits.max_string_bytes) + " bytes");
        const auto c = static_cast<unsigned char>(m_text[i]);
        if (c == '"') break;
        if (c < 0x20) fail_at(i, "syntax error: control character in a string (write it as \\u00XX)");
        if (c >= 0x80) {
            const std::size_t length = utf8_length(m_text, i);
            if (length == 0) fail_at(i, "invalid UTF-8 in a string");
            buffer.append(m_text.data() + i, length);
            i += length;
            continue;
        }
        if (c != '\\') {
            buffer += static_cast<char>(c);
            ++i;
            continue;
        }
        if (i + 1 >= m_text.size()) fail_at(start, "syntax error: unterminated string");
        const char escape = m_text[i + 1];
        i += 2;
        switch (escape) {
        case '"': buffer += '"'; break;
        case '\\': buffer += '\\'; break;
        case '/': buffer += '/'; break;
        case 'b': buffer += '\b'; break;
        case 'f': buffer += '\f'; break;
        case 'n': buffer += '\n'; break;
        case 'r': buffer += '\r'; break;
        case 't': buffer += '\t'; break;
        case 'u': {
            auto read_hex = [&](std::size_t at) -> std::uint32_t {
                if (at + 4 > m_text.size()) fail_at(at - 2, "syntax error: \\u needs four hex digits");
                std::uint32_t code = 0;
                for (std::size_t k = 0; k < 4; ++k) {
                    const int digit = hex_value(m_text[at + k]);
                    if (digit < 0) fail_at(at - 2, "syntax error: \\u needs four hex digits");
                    code = code * 16 + static_cast<std::uint32_t>(digit);
                }
                return code;
            };
            std::uint32_t code = read_hex(i);
            i += 4;
            if (code >= 0xDC00 && code <= 0xDFFF) fail_at(i - 6, "invalid \\u escape: a lone low surrogate");
            if (code >= 0xD800 && code <= 0xDBFF) {
                if (i + 2 > m_text.size() || m_text[i] != '\\' || m_text[i + 1] != 'u')
                    fail_at(i - 6, "invalid \\u escape: a high surrogate not followed by a low one");
                const std::uint32_t low = read_hex(i + 2);
                if (low < 0xDC00 || low > 0xDFFF)
                    fail_at(i - 6, "invalid \\u escape: a high surrogate not followed by a low one");
                i += 6;
                code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            }
            append_utf8(buffer, code);
            break;
        }
        default: fail_at(i - 2, std::string("syntax error: unknown escape '\\") + escape + "'");
        }
    }
    m_pos = i + 1;
    return buffer;
}

// Scans one JSON number from m_pos and returns its value. Digits are gathered into a 64-bit
// mantissa while the grammar is checked; up to 19 significant digits whose mantissa is at most 2^53
// with a decimal exponent in [-22, 22] are exact doubles and one correctly rounded multiplication or
// division gives the result (Clinger's fast path). Anything else goes to std::from_chars.
double Reader::scan_number(bool& integral) {
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const std::size_t start = m_pos;
    const char* const text = m_text.data();
    const std::size_t n = m_text.size();
    std::size_t i = start;
    const bool negative = i < n && text[i] == '-';
    if (negative) ++i;
    if (i >= n || !is_digit(text[i])) fail_at(start, "syntax error: invalid number");
    std::uint64_t mantissa = 0;
    int significant = 0;
    int exponent = 0;
    bool inexact = false; // more than 19 significant digits
    if (text[i] == '0') {
        ++i;
        if (i < n && is_digit(text[i])) fail_at(start, "syntax error: leading zero in a number");
    } else {
        while (i < n && is_digit(text[i])) {
            if (significant < 19) {
                mantissa = mantissa * 10 + static_cast<std::uint64_t>(text[i] - '0');
                ++significant;
            } else {
                inexact = true;
                ++exponent;
            }
            ++i;
        }
    }
    integral = true;
    if (i < n && text[i] == '.') {
        integral = false;
        ++i;
        if (i >= n || !is_digit(text[i])) fail_at(start, "syntax error: a digit must follow '.' in a number");
        // Leading zeros of "0.000123" only move the exponent; then eight digits at a time (SWAR),
        // four, and one by one past what 19 significant digits hold.
        if (mantissa == 0)
            while (i < n && text[i] == '0') {
                ++i;
                --exponent;
            }
        while (significant + 8 <= 19 && i + 8 <= n && eight_digits(text + i)) {
            mantissa = mantissa * 100000000 + eight_digit_value(text + i);
            significant += 8;
            exponent -= 8;
            i += 8;
        }
        if (significant + 4 <= 19 && i + 4 <= n && four_digits(text + i)) {
            mantissa = mantissa * 10000 + four_digit_value(text + i);
            significant += 4;
            exponent -= 4;
            i += 4;
        }
        while (i < n && is_digit(text[i])) {
            if (significant < 19) {
                mantissa = mantissa * 10 + static_cast<std::uint64_t>(text[i] - '0');
                ++significant;
                --exponent;
            } else {
                inexact = true;
            }
            ++i;
        }
    }
    if (i < n && (text[i] == 'e' || text[i] == 'E')) {
        integral = false;
        ++i;
        bool negative_exponent = false;
        if (i < n && (text[i] == '+' || text[i] == '-')) negative_exponent = text[i++] == '-';
        if (i >= n || !is_digit(text[i])) fail_at(start, "syntax error: a digit must follow the exponent");
        int written = 0;
        while (i < n && is_digit(text[i])) {
            if (written < 100000) written = written * 10 + (text[i] - '0');
            ++i;
        }
        exponent += negative_exponent ? -written : written;
    }
    m_pos = i;
    if (mantissa == 0 && !inexact) return negative ? -0.0 : 0.0;
    if (!inexact && mantissa <= (std::uint64_t{1} << 53) && exponent >= -22 && exponent <= 22) {
        const auto m = static_cast<double>(mantissa);
        const double value = exponent < 0 ? m / kPow10[-exponent] : m * kPow10[exponent];
        return negative ? -value : value;
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(text + start, text + i, value);
    if (error == std::errc::result_out_of_range) {
        // Overflow is an error; underflow reads as the nearest double (0 or a subnormal), as strtod does.
        const std::string copy(text + start, i - start);
        value = std::strtod(copy.c_str(), nullptr);
        if (!std::isfinite(value)) fail_at(start, "non-finite number '" + copy + "'");
    } else if (error != std::errc() || end != text + i) {
        fail_at(start, "syntax error: invalid number");
    }
    return value;
}

NumberToken Reader::lex_number() {
    const std::size_t start = m_pos;
    NumberToken token;
    token.value = scan_number(token.integral);
    token.text = m_text.substr(start, m_pos - start);
    if (token.integral) {
        const char* first = token.text.data();
        const char* last = first + token.text.size();
        if (token.text[0] == '-') {
            const auto [e, err] = std::from_chars(first, last, token.int64);
            token.is_int64 = err == std::errc() && e == last;
        } else {
            const auto [e, err] = std::from_chars(first, last, token.uint64);
            token.is_uint64 = err == std::errc() && e == last;
            if (token.is_uint64 && token.uint64 <= static_cast<std::uint64_t>(INT64_MAX)) {
                token.is_int64 = true;
                token.int64 = static_cast<std::int64_t>(token.uint64);
            }
        }
    }
    return token;
}

Reader::RowResult Reader::number_row(double* out, std::size_t capacity) {
    if (expect_value_start() != '[') wrong_kind("an array");
    if (m_stack.size() >= m_limits.max_depth)
        fail("nesting deeper than " + std::to_string(m_limits.max_depth) + " levels", "");
    ++m_pos;
    RowResult result;
    skip_space();
    if (m_pos < m_text.size() && m_text[m_pos] == ']') {
        ++m_pos;
        return result;
    }
    for (;;) {
        skip_space();
        if (m_pos >= m_text.size()) fail_at(m_pos, "syntax error: unexpected end of text inside an array");
        const char c = m_text[m_pos];
        if (c != '-' && !is_digit(c)) {
            result.bad_entry = result.count;
            result.bad_offset = m_pos;
            m_value_start = m_pos;
            return result;
        }
        bool integral = false;
        m_row_entry = result.count;
        const double value = scan_number(integral);
        m_row_entry.reset();
        if (result.count < capacity) out[result.count] = value;
        ++result.count;
        skip_space();
        if (m_pos >= m_text.size()) fail_at(m_pos, "syntax error: unexpected end of text inside an array");
        if (m_text[m_pos] == ',') {
            ++m_pos;
            continue;
        }
        if (m_text[m_pos] == ']') {
            ++m_pos;
            return result;
        }
        fail_at(m_pos, "syntax error: expected ',' or ']' after an array element");
    }
}

double Reader::number() {
    if (expect_value_start() != '-' && !is_digit(m_text[m_pos])) wrong_kind("a number");
    bool integral = false;
    return scan_number(integral);
}

NumberToken Reader::number_token() {
    if (expect_value_start() != '-' && !is_digit(m_text[m_pos])) wrong_kind("a number");
    return lex_number();
}

std::string_view Reader::string() {
    if (expect_value_start() != '"') wrong_kind("a string");
    return lex_string(m_string_buffer);
}

bool Reader::boolean() {
    const char c = expect_value_start();
    if (m_text.compare(m_pos, 4, "true") == 0) {
        m_pos += 4;
        return true;
    }
    if (m_text.compare(m_pos, 5, "false") == 0) {
        m_pos += 5;
        return false;
    }
    if (c == 't' || c == 'f') fail("syntax error: invalid literal");
    wrong_kind("true or false");
}

void Reader::null() {
    const char c = expect_value_start();
    if (m_text.compare(m_pos, 4, "null") == 0) {
        m_pos += 4;
        return;
    }
    if (c == 'n') fail("syntax error: invalid literal");
    wrong_kind("null");
}

std::string_view Reader::skip() {
    const Kind kind = peek();
    const std::size_t start = m_value_start;
    auto scalar = [this](Kind k) {
        switch (k) {
        case Kind::null: null(); break;
        case Kind::boolean: boolean(); break;
        case Kind::number: lex_number(); break;
        case Kind::string: lex_string(m_string_buffer); break;
        default: break;
        }
    };
    if (kind != Kind::array && kind != Kind::object) {
        scalar(kind);
        return m_text.substr(start, m_pos - start);
    }
    const std::size_t base = m_stack.size();
    push(kind == Kind::array);
    std::string_view key;
    while (m_stack.size() > base) {
        const bool more = m_stack.back().array ? next_element() : next_member(key);
        if (!more) continue;
        const Kind next = peek();
        if (next == Kind::array || next == Kind::object)
            push(next == Kind::array);
        else
            scalar(next);
    }
    return m_text.substr(start, m_pos - start);
}

bool Reader::at_end() {
    skip_space();
    return m_pos >= m_text.size();
}

void Reader::finish() {
    if (!at_end()) fail_at(m_pos, "syntax error: unexpected text after the JSON value");
}

} // namespace smd::json
