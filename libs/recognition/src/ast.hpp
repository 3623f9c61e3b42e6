#pragma once
// Private: the syntax tree of a token regular expression, its simplification and canonical printing,
// and the constructors state elimination builds its expressions with (to_regex, automaton_ops.cpp).

#include <smd/recognition/token.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace smd::recognition::detail {

// A node of the expression tree. The parser never produces an empty concatenation or alternation,
// and never stacks repetition operators directly (x** is read as x*), so every tree is at most about
// three levels deeper than its parenthesis nesting. The empty concatenation is ε, the empty word,
// which patterns cannot write: only state elimination builds it.
struct Node {
    enum class Kind : std::uint8_t { token, concat, alternate, star, plus, quest };

    Kind kind = Kind::token;
    Token token = 0;            // Kind::token only
    std::vector<Node> children; // Concat, Alternate: two or more (Concat: none for ε); Star, Plus, Quest: exactly one

    static Node literal(Token token);
    static Node concat(std::vector<Node> children);
    static Node alternate(std::vector<Node> children);
    static Node repeat(Kind kind, Node child);
    static Node epsilon() { return concat({}); }

    bool is_repeat() const noexcept { return kind == Kind::star || kind == Kind::plus || kind == Kind::quest; }
    bool is_epsilon() const noexcept { return kind == Kind::concat && children.empty(); }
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
// concatenation; ε is "ε". Parses back to the same tree when the tree is simplified (and not ε).
std::string to_text(const Node& node);

// State elimination's terms and their constructors, which simplify while they build, by rules of
// their own (what they print is what the overlap reports show): a term may be ∅ (nullopt) or ε, and
// ε never stands inside a larger term, an alternation with ε being x? or (x|y)?.
//   alternate_terms: nested alternations flattened, ∅ and duplicates dropped (first occurrence kept),
//     x and x+ dropped beside x*; with ε, every x+ becomes x*, and ε is dropped when some
//     alternative is then starred. ∅ when nothing is left.
//   concat_terms: ∅ when a part is; nested concatenations flattened, ε dropped, and after each
//     element the end rewritten while it can be: x* x* = x*, x+ x* = x* x+ = x+, and Y Y* = Y* Y = Y+
//     for Y one element or a sequence of them.
//   star_term: ∅* = ε* = ε, (x*)* = (x+)* = x*, ((x|y)?)* = (x|y)*.
using Term = std::optional<Node>;
Term alternate_terms(std::vector<Term> alternatives);
Term concat_terms(std::vector<Term> parts);
Node star_term(Term body);

} // namespace smd::recognition::detail
