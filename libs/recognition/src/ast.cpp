// Expression trees of token patterns: construction, simplification and canonical printing. The
// simplification pass plays the role of RE2's Regexp::Simplify (DESIGN §6.4): it only rewrites to
// equal languages, so that the Thompson program and the subset construction start smaller and so
// that Pattern::to_string() reads like what a person would have written. State elimination's term
// constructors (to_regex) simplify the expressions it builds as it builds them, with rules of their
// own: they also meet ∅ and ε, and the overlap reports print what they make.
#include "ast.hpp"

#include <algorithm>
#include <span>
#include <unordered_set>
#include <utility>

namespace smd::recognition::detail {

Node Node::literal(Token token) {
    Node node;
    node.kind = Kind::token;
    node.token = token;
    return node;
}

Node Node::concat(std::vector<Node> children) {
    Node node;
    node.kind = Kind::concat;
    node.children = std::move(children);
    return node;
}

Node Node::alternate(std::vector<Node> children) {
    Node node;
    node.kind = Kind::alternate;
    node.children = std::move(children);
    return node;
}

Node Node::repeat(Kind kind, Node child) {
    Node node;
    node.kind = kind;
    node.children.push_back(std::move(child));
    return node;
}

bool nullable(const Node& node) {
    switch (node.kind) {
    case Node::Kind::token: return false;
    case Node::Kind::star:
    case Node::Kind::quest: return true;
    case Node::Kind::plus: return nullable(node.children.front());
    case Node::Kind::concat:
        for (const Node& child : node.children)
            if (!nullable(child)) return false;
        return true;
    case Node::Kind::alternate:
        for (const Node& child : node.children)
            if (nullable(child)) return true;
        return false;
    }
    return false;
}

namespace {

using Kind = Node::Kind;

// r{min,max} with min in {0, 1} and max in {1, ∞}: the bounds of each repetition kind.
struct Bounds {
    int min;
    bool unbounded;
};

Bounds bounds_of(Kind kind) {
    switch (kind) {
    case Kind::star: return {0, true};
    case Kind::plus: return {1, true};
    case Kind::quest: return {0, false};
    default: return {1, false};
    }
}

Kind kind_of_bounds(Bounds bounds) {
    if (bounds.unbounded) return bounds.min == 0 ? Kind::star : Kind::plus;
    return Kind::quest; // {1, 1} never reaches here
}

// (x^a)^b for repetition kinds a (inner) and b (outer).
Kind combine_repeats(Kind inner, Kind outer) {
    if (inner == outer) return inner;
    return Kind::star; // any mix of *, + and ? is *
}

Node make_alternate(std::vector<Node> alternatives);
Node make_repeat(Kind kind, Node child);

// Flattens nested alternations, drops duplicates (first occurrence kept, order otherwise preserved).
Node make_alternate(std::vector<Node> alternatives) {
    std::vector<Node> flat;
    for (Node& alternative : alternatives) {
        if (alternative.kind == Kind::alternate) {
            for (Node& inner : alternative.children)
                flat.push_back(std::move(inner));
        } else {
            flat.push_back(std::move(alternative));
        }
    }
    std::vector<Node> unique;
    std::unordered_set<std::string> seen;
    for (Node& alternative : flat)
        if (seen.insert(to_text(alternative)).second) unique.push_back(std::move(alternative));
    if (unique.size() == 1) return std::move(unique.front());
    return Node::alternate(std::move(unique));
}

// Under a star, ε and repetition inside the starred expression add nothing: (x*|y)* = (x|y)*, and a
// concatenation of nullable parts is the alternation of its parts: (x* y?)* = (x|y)*.
Node strip_under_star(Node node) {
    if (node.is_repeat()) return strip_under_star(std::move(node.children.front()));
    if (node.kind == Kind::alternate) {
        for (Node& alternative : node.children)
            alternative = strip_under_star(std::move(alternative));
        return make_alternate(std::move(node.children));
    }
    if (node.kind == Kind::concat && nullable(node)) {
        for (Node& part : node.children)
            part = strip_under_star(std::move(part));
        return make_alternate(std::move(node.children));
    }
    return node;
}

Node make_repeat(Kind kind, Node child) {
    if (child.is_repeat()) {
        const Kind combined = combine_repeats(child.kind, kind);
        return make_repeat(combined, std::move(child.children.front()));
    }
    if (kind == Kind::plus && nullable(child)) kind = Kind::star;
    if (kind == Kind::quest && nullable(child)) return child;
    if (kind == Kind::star) {
        Node stripped = strip_under_star(std::move(child));
        return Node::repeat(Kind::star, std::move(stripped));
    }
    return Node::repeat(kind, std::move(child));
}

// The base and bounds of a concatenation element: x* is (x, 0, ∞), x is (x, 1, 1).
const Node& base_of(const Node& node) { return node.is_repeat() ? node.children.front() : node; }
Bounds element_bounds(const Node& node) { return node.is_repeat() ? bounds_of(node.kind) : Bounds{1, false}; }

// x^a x^b for one base x, when the result is a single repetition: at least one side unbounded and
// at most one mandatory copy (x x* = x+, x* x* = x*, x? x+ = x+; x+ x+ and x? x? stay).
bool merge_adjacent(std::vector<Node>& parts) {
    if (parts.size() < 2) return false;
    Node& left = parts[parts.size() - 2];
    Node& right = parts.back();
    const Bounds a = element_bounds(left);
    const Bounds b = element_bounds(right);
    if (!(a.unbounded || b.unbounded) || a.min + b.min > 1) return false;
    if (!(base_of(left) == base_of(right))) return false;
    Node base = left.is_repeat() ? std::move(left.children.front()) : std::move(left);
    parts.pop_back();
    parts.back() = make_repeat(kind_of_bounds({a.min + b.min, true}), std::move(base));
    return true;
}

Node make_concat(std::vector<Node> parts) {
    std::vector<Node> out;
    auto push = [&out](Node part) {
        out.push_back(std::move(part));
        while (merge_adjacent(out)) {
        }
    };
    for (Node& part : parts) {
        if (part.kind == Kind::concat) {
            for (Node& inner : part.children)
                push(std::move(inner));
        } else {
            push(std::move(part));
        }
    }
    if (out.size() == 1) return std::move(out.front());
    return Node::concat(std::move(out));
}

void print(const Node& node, std::string& out) {
    switch (node.kind) {
    case Kind::token: out += token_name(node.token); return;
    case Kind::concat:
        if (node.children.empty()) out += "ε";
        for (std::size_t i = 0; i < node.children.size(); ++i) {
            if (i > 0) out += ' ';
            const Node& part = node.children[i];
            const bool parens = part.kind == Kind::alternate || part.kind == Kind::concat;
            if (parens) out += '(';
            print(part, out);
            if (parens) out += ')';
        }
        return;
    case Kind::alternate:
        for (std::size_t i = 0; i < node.children.size(); ++i) {
            if (i > 0) out += '|';
            const bool parens = node.children[i].kind == Kind::alternate;
            if (parens) out += '(';
            print(node.children[i], out);
            if (parens) out += ')';
        }
        return;
    case Kind::star:
    case Kind::plus:
    case Kind::quest: {
        const Node& child = node.children.front();
        const bool parens = child.kind != Kind::token;
        if (parens) out += '(';
        print(child, out);
        if (parens) out += ')';
        out += node.kind == Kind::star ? '*' : node.kind == Kind::plus ? '+' : '?';
        return;
    }
    }
}

} // namespace

Node simplify(Node node) {
    switch (node.kind) {
    case Kind::token: return node;
    case Kind::concat:
        for (Node& child : node.children)
            child = simplify(std::move(child));
        return make_concat(std::move(node.children));
    case Kind::alternate:
        for (Node& child : node.children)
            child = simplify(std::move(child));
        return make_alternate(std::move(node.children));
    case Kind::star:
    case Kind::plus:
    case Kind::quest: return make_repeat(node.kind, simplify(std::move(node.children.front())));
    }
    return node;
}

std::string to_text(const Node& node) {
    std::string out;
    print(node, out);
    return out;
}

namespace {

// The elements a term stands for inside a concatenation: a concatenation's parts, any other term itself.
std::span<const Node> elements(const Node& term) {
    if (term.kind == Kind::concat) return term.children;
    return {&term, 1};
}

// `seq` has the elements `tail` just before position `end`.
bool ends_with(const std::vector<Node>& seq, std::size_t end, std::span<const Node> tail) {
    if (end < tail.size()) return false;
    return std::equal(tail.begin(), tail.end(), seq.begin() + static_cast<std::ptrdiff_t>(end - tail.size()));
}

// body+, where ε, a repetition or an optional body gives body*.
Node plus_term(Node body) {
    if (body.is_epsilon() || body.is_repeat()) return star_term(std::move(body));
    return Node::repeat(Kind::plus, std::move(body));
}

// Rewrites the end of `seq`, just grown by one element, until no rule of concat_terms applies.
void reduce_end(std::vector<Node>& seq) {
    for (bool changed = true; changed;) {
        changed = false;
        const std::size_t n = seq.size();
        if (n < 2) return;
        const Node& last = seq[n - 1];
        const Node& prev = seq[n - 2];
        // Y* Y*, Y+ Y* → drop the star; Y* Y+ → Y+.
        if (last.kind == Kind::star && (prev.kind == Kind::star || prev.kind == Kind::plus) &&
            last.children.front() == prev.children.front()) {
            seq.pop_back();
            changed = true;
            continue;
        }
        if (last.kind == Kind::plus && prev.kind == Kind::star && last.children.front() == prev.children.front()) {
            Node plus = std::move(seq.back());
            seq.pop_back();
            seq.back() = std::move(plus);
            changed = true;
            continue;
        }
        // Y Y* → Y+ (Y possibly a sequence).
        if (last.kind == Kind::star) {
            const std::span<const Node> y = elements(last.children.front());
            if (ends_with(seq, n - 1, y)) {
                const std::size_t keep = n - 1 - y.size();
                Node plus = plus_term(std::move(seq.back().children.front()));
                seq.resize(keep);
                seq.push_back(std::move(plus));
                changed = true;
                continue;
            }
        }
        // Y* Y → Y+.
        for (std::size_t m = 1; m < n; ++m) {
            const Node& star = seq[n - 1 - m];
            if (star.kind != Kind::star) continue;
            const std::span<const Node> y = elements(star.children.front());
            if (y.size() != m || !ends_with(seq, n, y)) continue;
            Node plus = plus_term(std::move(seq[n - 1 - m].children.front()));
            seq.resize(n - 1 - m);
            seq.push_back(std::move(plus));
            changed = true;
            break;
        }
    }
}

} // namespace

Term alternate_terms(std::vector<Term> alternatives) {
    std::vector<Node> flat;
    bool has_epsilon = false;
    const auto add = [&](Node node) {
        if (node.is_epsilon()) {
            has_epsilon = true;
            return;
        }
        if (std::find(flat.begin(), flat.end(), node) == flat.end()) flat.push_back(std::move(node));
    };
    for (Term& alternative : alternatives) {
        if (!alternative) continue;
        Node body = std::move(*alternative);
        if (body.kind == Kind::quest) {
            has_epsilon = true;
            Node inner = std::move(body.children.front());
            body = std::move(inner);
        }
        if (body.kind == Kind::alternate) {
            for (Node& inner : body.children)
                add(std::move(inner));
        } else {
            add(std::move(body));
        }
    }
    // X ⊆ X*, X+ ⊆ X*: drop them beside X*; ε beside a star is redundant; ε | X+ = X*.
    std::vector<bool> covered(flat.size(), false);
    for (std::size_t i = 0; i < flat.size(); ++i)
        for (std::size_t j = 0; j < flat.size(); ++j) {
            const Node& star = flat[j];
            const Node& node = flat[i];
            if (j != i && star.kind == Kind::star &&
                (star.children.front() == node ||
                 (node.kind == Kind::plus && star.children.front() == node.children.front())))
                covered[i] = true;
        }
    std::vector<Node> kept;
    for (std::size_t i = 0; i < flat.size(); ++i)
        if (!covered[i]) kept.push_back(std::move(flat[i]));
    if (has_epsilon) {
        for (Node& node : kept)
            if (node.kind == Kind::plus) {
                node = star_term(std::move(node.children.front()));
                has_epsilon = false;
            }
        for (const Node& node : kept)
            if (node.kind == Kind::star) has_epsilon = false;
    }
    if (kept.empty()) return has_epsilon ? Term{Node::epsilon()} : std::nullopt;
    if (kept.size() == 1 && !has_epsilon) return std::move(kept.front());
    Node alternation = kept.size() == 1 ? std::move(kept.front()) : Node::alternate(std::move(kept));
    if (has_epsilon) return Node::repeat(Kind::quest, std::move(alternation));
    return alternation;
}

Term concat_terms(std::vector<Term> parts) {
    std::vector<Node> seq;
    const auto push = [&seq](Node element) {
        seq.push_back(std::move(element));
        reduce_end(seq);
    };
    for (Term& part : parts) {
        if (!part) return std::nullopt;
        if (part->kind == Kind::concat) { // ε included: no elements
            for (Node& element : part->children)
                push(std::move(element));
        } else {
            push(std::move(*part));
        }
    }
    if (seq.empty()) return Node::epsilon();
    if (seq.size() == 1) return std::move(seq.front());
    return Node::concat(std::move(seq));
}

Node star_term(Term body) {
    if (!body || body->is_epsilon()) return Node::epsilon();
    if (body->kind == Kind::star) return std::move(*body);
    if (body->kind == Kind::plus) return star_term(std::move(body->children.front()));
    if (body->kind == Kind::quest) {
        Node inner = std::move(body->children.front());
        std::vector<Term> rest;
        if (inner.kind == Kind::alternate) {
            for (Node& alternative : inner.children)
                rest.emplace_back(std::move(alternative));
        } else {
            rest.emplace_back(std::move(inner));
        }
        return star_term(alternate_terms(std::move(rest)));
    }
    return Node::repeat(Kind::star, std::move(*body));
}

} // namespace smd::recognition::detail
