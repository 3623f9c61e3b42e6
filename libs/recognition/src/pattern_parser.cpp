// Parser of token patterns (syntax: docs/formats.md#action-library--smd-library1-libraryjson): tokens
// read longest-name first so glued tokens work ("T_YT_Z" is T_Y T_Z), juxtaposition, `|` (or the
// thesis tables' escaped `\|`), postfix `*`, `+`, `?` and parentheses. Recursive descent over
//     alternation := concatenation ('|' concatenation)*
//     concatenation := repetition+
//     repetition := atom ('*' | '+' | '?')*
//     atom := TOKEN | '(' alternation ')'
// recursing only at '(' and refusing nesting past a limit (RE2's parser also bounds its depth).
// Empty alternatives and groups are rejected rather than read as ε: in an action library they are
// almost always a typo, and `?` says "optional" explicitly. Also parse_tokens() for token strings.
#include "pattern_parser.hpp"

#include <smd/error.hpp>
#include <smd/recognition/pattern.hpp>

#include <cstdio>
#include <string>

namespace smd::recognition {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_name_char(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
// Where a glued token may begin: every token name starts with "T_" or "R_".
bool starts_token(std::string_view rest) {
    return rest.size() >= 2 && (rest[0] == 'T' || rest[0] == 'R') && rest[1] == '_';
}

std::string describe_char(char c) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x21 && byte < 0x7f) return std::string("'") + c + "'";
    char buffer[16];
    std::snprintf(buffer, sizeof buffer, "byte 0x%02X", static_cast<unsigned>(byte));
    return buffer;
}

// Reads one token name at text[pos] (a name character). A name is accepted when what follows is not
// a name character or is the start of another token; otherwise the whole word is unknown. The
// reported word stops where a later token would start, so "T_Z T_WT_Y" blames 'T_W'.
struct TokenRead {
    std::optional<Token> token;
    std::size_t length = 0; // of the token, or of the unknown word
};

TokenRead read_token(std::string_view text, std::size_t pos) {
    const std::string_view rest = text.substr(pos);
    if (const auto prefix = token_prefix(rest)) {
        const std::size_t end = prefix->second;
        if (end == rest.size() || !is_name_char(rest[end]) || starts_token(rest.substr(end)))
            return {prefix->first, end};
    }
    std::size_t end = 1;
    while (end < rest.size() && is_name_char(rest[end]) && !starts_token(rest.substr(end)))
        ++end;
    return {std::nullopt, end};
}

class Parser {
public:
    Parser(std::string_view text, std::string_view action_name, std::size_t max_nesting)
        : m_text(text), m_where("action '" + std::string(action_name) + "'"), m_max_nesting(max_nesting) {}

    detail::Node parse() {
        skip_space();
        if (at_end()) fail(0, "empty pattern");
        detail::Node node = alternation();
        if (!at_end()) {
            if (peek() == ')') fail(m_pos, "unbalanced ')'");
            fail(m_pos, "unexpected " + describe_char(peek())); // not reached: concatenation stops only at | ) end
        }
        return node;
    }

private:
    using Node = detail::Node;

    [[noreturn]] void fail(std::size_t pos, const std::string& message) const {
        Location location;
        location.column = pos + 1;
        location.where = m_where;
        throw Error(location, message + " at column " + std::to_string(pos + 1));
    }

    bool at_end() const { return m_pos >= m_text.size(); }
    char peek() const { return m_text[m_pos]; }
    void skip_space() {
        while (!at_end() && is_space(peek()))
            ++m_pos;
    }
    // At `|` or `\|`: the length of the bar, else 0.
    std::size_t bar_length() const {
        if (at_end()) return 0;
        if (peek() == '|') return 1;
        if (peek() == '\\' && m_pos + 1 < m_text.size() && m_text[m_pos + 1] == '|') return 2;
        return 0;
    }

    Node alternation() {
        std::vector<Node> alternatives;
        std::optional<std::size_t> bar; // position of the '|' before the current alternative
        while (true) {
            skip_space();
            if (!at_end() && peek() == ')' && m_depth == 0) fail(m_pos, "unbalanced ')'");
            if (at_end() || peek() == ')' || bar_length() > 0) {
                // An empty alternative: blame the bar next to it.
                const std::size_t where = bar ? *bar : m_pos;
                fail(where, "empty alternative (use '?' to make a part optional)");
            }
            alternatives.push_back(concatenation());
            skip_space();
            const std::size_t length = bar_length();
            if (length == 0) break;
            bar = m_pos;
            m_pos += length;
        }
        if (alternatives.size() == 1) return std::move(alternatives.front());
        return Node::alternate(std::move(alternatives));
    }

    Node concatenation() {
        std::vector<Node> parts;
        while (true) {
            skip_space();
            if (at_end() || peek() == ')' || bar_length() > 0) break;
            parts.push_back(repetition());
        }
        if (parts.size() == 1) return std::move(parts.front());
        return Node::concat(std::move(parts));
    }

    Node repetition() {
        Node node = atom();
        while (true) {
            skip_space();
            if (at_end()) break;
            const char c = peek();
            Node::Kind kind;
            if (c == '*')
                kind = Node::Kind::star;
            else if (c == '+')
                kind = Node::Kind::plus;
            else if (c == '?')
                kind = Node::Kind::quest;
            else
                break;
            ++m_pos;
            // Stacked operators combine at once (x*+ is x*), so the tree never grows deeper than
            // the parentheses allow.
            if (node.is_repeat()) {
                node.kind = node.kind == kind ? kind : Node::Kind::star;
            } else {
                node = Node::repeat(kind, std::move(node));
            }
        }
        return node;
    }

    Node atom() {
        const char c = peek();
        if (c == '*' || c == '+' || c == '?') fail(m_pos, std::string("'") + c + "' with nothing to repeat");
        if (c == '(') {
            const std::size_t open = m_pos;
            if (m_depth >= m_max_nesting)
                fail(open, "parentheses nested deeper than " + std::to_string(m_max_nesting) + " levels");
            ++m_pos;
            skip_space();
            if (!at_end() && peek() == ')') fail(open, "empty group '()'");
            if (at_end()) fail(open, "unbalanced '(': missing ')'");
            ++m_depth;
            Node inner = alternation();
            --m_depth;
            skip_space();
            if (at_end()) fail(open, "unbalanced '(': missing ')'");
            ++m_pos; // ')': alternation() stops only at ')', a bar (consumed) or the end
            return inner;
        }
        if (c == '\\') fail(m_pos, "unexpected '\\' (only '\\|' is an escape)");
        if (!is_name_char(c)) fail(m_pos, "unexpected " + describe_char(c) + " (expected a token or '(')");
        const TokenRead read = read_token(m_text, m_pos);
        if (!read.token) fail(m_pos, "unknown token '" + std::string(m_text.substr(m_pos, read.length)) + "'");
        m_pos += read.length;
        return Node::literal(*read.token);
    }

    std::string_view m_text;
    std::string m_where;
    std::size_t m_max_nesting;
    std::size_t m_pos = 0;
    std::size_t m_depth = 0;
};

} // namespace

namespace detail {

Node parse_pattern(std::string_view text, std::string_view action_name, std::size_t max_nesting) {
    return Parser(text, action_name, max_nesting).parse();
}

} // namespace detail

std::vector<Token> parse_tokens(std::string_view text) {
    std::vector<Token> tokens;
    std::size_t pos = 0;
    auto fail = [](std::size_t at, const std::string& message) {
        Location location;
        location.column = at + 1;
        throw Error(location, message + " at column " + std::to_string(at + 1));
    };
    while (pos < text.size()) {
        if (is_space(text[pos])) {
            ++pos;
            continue;
        }
        if (!is_name_char(text[pos])) fail(pos, "unexpected " + describe_char(text[pos]) + " (expected a token)");
        const TokenRead read = read_token(text, pos);
        if (!read.token) fail(pos, "unknown token '" + std::string(text.substr(pos, read.length)) + "'");
        tokens.push_back(*read.token);
        pos += read.length;
    }
    return tokens;
}

} // namespace smd::recognition
