#pragma once
// Private: the subset construction from a Thompson program to a complete DFA.

#include "nfa.hpp"

#include <smd/recognition/pattern.hpp>

#include <cstddef>
#include <string_view>

namespace smd::recognition::detail {

// Reachable subsets only, the empty subset being the dead state. Throws smd::Error located at
// "action '<action_name>'" when more than max_states states would be needed. Not minimized.
Dfa determinize(const Nfa& nfa, std::size_t max_states, std::string_view action_name);

} // namespace smd::recognition::detail
