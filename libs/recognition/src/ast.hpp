#pragma once
// Private: the syntax tree of a token regular expression, its simplification and canonical printing.

#include <smd/recognition/token.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace smd::recognition::detail {

// A node of the expression tree. The parser never produces an empty concatenation or alternation,
// and never stacks repetition operators directly (x** is read as x*), so every tree is at most about
// three levels deeper than its parenthesis nesting.
struct Node {
    enum class Kind : std::uint8_t { Token, Concat, Alternate, Star, Plus, Quest };

    Kind kind = Kind::Token;
    Token token = 0;            // Kind::Token only
    std::vector<Node> children; // Concat, Alternate: two or more; Star, Plus, Quest: exactly one

    static Node literal(Token token);
    static Node concat(std::vector<Node> children);
    static Node alternate(std::vector<Node> children);
    static Node repeat(Kind kind, Node child);

    bool is_repeat() const noexcept { return kind == Kind::Star || kind == Kind::Plus || kind == Kind::Quest; }
    friend bool operator==(const Node&, const Node&) = default;
};

// Accepts the empty word.
bool nullable(const Node& node);

// A tree of the same language with nested concatenations and alternations flattened, duplicate
// alternatives dropped and repetitions normalized: x** = x*, (x+)* = x*, (x?)+ = x*, (x*)? = x*,
// (x|y*)* = (x|y)*, (x* y?)* = (x|y)*, x+ with x nullable = x*, x? with x nullable = x,
// and adjacent repetitions of one subexpression merged: x x* = x* x = x+, x* x* = x*, x? x* = x*, ...
Node simplify(Node node);

// Canonical text: tokens separated by one space, `|` unspaced, parentheses only around a
// concatenation or alternation inside a repetition, and around an alternation inside a
// concatenation. Parses back to the same tree when the tree is simplified.
std::string to_text(const Node& node);

} // namespace smd::recognition::detail
