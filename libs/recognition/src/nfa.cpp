// Thompson's construction (Thompson 1968; thesis §4.2.4, first step of the overlap check) from a
// pattern tree to an RE2-style program of Token / Split / Match instructions, ε-closures over it,
// and the state-set simulation that serves as the second matching engine of the differential tests.
#include "nfa.hpp"

#include <utility>

namespace smd::recognition::detail {

namespace {

// A fragment under construction: its entry and the dangling exits still to be patched. An exit is
// instruction index * 2 + (0 for out, 1 for out1).
struct Fragment {
    std::uint32_t start = 0;
    std::vector<std::uint32_t> exits;
};

class Compiler {
public:
    Nfa compile(const Node& node) {
        m_nfa.insts.push_back(Inst{Inst::Op::match, 0, 0, 0});
        Fragment whole = build(node);
        patch(whole.exits, 0);
        m_nfa.start = whole.start;
        return std::move(m_nfa);
    }

private:
    std::uint32_t emit(Inst inst) {
        m_nfa.insts.push_back(inst);
        return static_cast<std::uint32_t>(m_nfa.insts.size() - 1);
    }

    void patch(const std::vector<std::uint32_t>& exits, std::uint32_t target) {
        for (const std::uint32_t exit : exits) {
            Inst& inst = m_nfa.insts[exit / 2];
            (exit % 2 == 0 ? inst.out : inst.out1) = target;
        }
    }

    static void append(std::vector<std::uint32_t>& to, const std::vector<std::uint32_t>& from) {
        to.insert(to.end(), from.begin(), from.end());
    }

    // Recursion follows the tree, whose depth the parser bounds.
    Fragment build(const Node& node) {
        switch (node.kind) {
        case Node::Kind::token: {
            const std::uint32_t at = emit(Inst{Inst::Op::token, node.token, 0, 0});
            return {at, {at * 2}};
        }
        case Node::Kind::concat: {
            Fragment first = build(node.children.front());
            std::vector<std::uint32_t> exits = std::move(first.exits);
            for (std::size_t i = 1; i < node.children.size(); ++i) {
                Fragment next = build(node.children[i]);
                patch(exits, next.start);
                exits = std::move(next.exits);
            }
            return {first.start, std::move(exits)};
        }
        case Node::Kind::alternate: {
            // A chain of splits: split(a, split(b, c)).
            Fragment last = build(node.children.back());
            for (std::size_t i = node.children.size() - 1; i-- > 0;) {
                Fragment branch = build(node.children[i]);
                const std::uint32_t split = emit(Inst{Inst::Op::split, 0, branch.start, last.start});
                append(branch.exits, last.exits);
                last = {split, std::move(branch.exits)};
            }
            return last;
        }
        case Node::Kind::star: {
            Fragment body = build(node.children.front());
            const std::uint32_t split = emit(Inst{Inst::Op::split, 0, body.start, 0});
            patch(body.exits, split);
            return {split, {split * 2 + 1}};
        }
        case Node::Kind::plus: {
            Fragment body = build(node.children.front());
            const std::uint32_t split = emit(Inst{Inst::Op::split, 0, body.start, 0});
            patch(body.exits, split);
            return {body.start, {split * 2 + 1}};
        }
        case Node::Kind::quest: {
            Fragment body = build(node.children.front());
            const std::uint32_t split = emit(Inst{Inst::Op::split, 0, body.start, 0});
            body.exits.push_back(split * 2 + 1);
            return {split, std::move(body.exits)};
        }
        }
        return {};
    }

    Nfa m_nfa;
};

} // namespace

Nfa compile_nfa(const Node& node) { return Compiler().compile(node); }

void epsilon_closure(const Nfa& nfa, std::span<const std::uint32_t> from, std::vector<std::uint32_t>& visited,
                     std::uint32_t mark, std::vector<std::uint32_t>& out) {
    // An explicit stack: ε-chains can be as long as the pattern.
    std::vector<std::uint32_t> stack(from.rbegin(), from.rend());
    while (!stack.empty()) {
        const std::uint32_t pc = stack.back();
        stack.pop_back();
        if (visited[pc] == mark) continue;
        visited[pc] = mark;
        const Inst& inst = nfa.insts[pc];
        if (inst.op == Inst::Op::split) {
            stack.push_back(inst.out1);
            stack.push_back(inst.out);
        } else {
            out.push_back(pc);
        }
    }
}

bool nfa_matches(const Nfa& nfa, std::span<const Token> tokens) {
    std::vector<std::uint32_t> visited(nfa.insts.size(), 0);
    std::uint32_t mark = 1;
    std::vector<std::uint32_t> current;
    const std::uint32_t start[] = {nfa.start};
    epsilon_closure(nfa, start, visited, mark, current);
    std::vector<std::uint32_t> targets;
    std::vector<std::uint32_t> next;
    for (const Token token : tokens) {
        targets.clear();
        for (const std::uint32_t pc : current)
            if (nfa.insts[pc].op == Inst::Op::token && nfa.insts[pc].token == token)
                targets.push_back(nfa.insts[pc].out);
        next.clear();
        epsilon_closure(nfa, targets, visited, ++mark, next);
        current.swap(next);
        if (current.empty()) return false;
    }
    for (const std::uint32_t pc : current)
        if (nfa.insts[pc].op == Inst::Op::match) return true;
    return false;
}

} // namespace smd::recognition::detail
