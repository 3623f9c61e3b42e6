// Pattern compilation along RE2's stages (DESIGN §6.4): parse → tree → simplify → Thompson program
// → subset construction under the state budget → Hopcroft minimization. The minimal DFA is what the
// Matcher runs (thesis §4.2.3) and what the overlap checks combine (§4.2.4).
#include <smd/recognition/pattern.hpp>

#include "dfa.hpp"
#include "nfa.hpp"
#include "pattern_parser.hpp"

namespace smd::recognition {

Pattern Pattern::compile(std::string_view text, std::string_view action_name, const PatternLimits& limits) {
    detail::Node tree = detail::simplify(detail::parse_pattern(text, action_name, limits.max_nesting));
    Pattern pattern;
    pattern.m_text = std::string(text);
    pattern.m_action = std::string(action_name);
    pattern.m_canonical = detail::to_text(tree);
    pattern.m_dfa = detail::determinize(detail::compile_nfa(tree), limits.max_dfa_states, action_name).minimized();
    return pattern;
}

std::string format_tokens(std::span<const Token> tokens) {
    std::string out;
    for (const Token token : tokens) {
        if (!out.empty()) out += ' ';
        out += token_name(token);
    }
    return out;
}

} // namespace smd::recognition
