// Motion token alphabet (thesis §4.2.2; naming fixed in docs/formats.md#action-library--smd-library1-libraryjson).
// Ids are dense so that automata can index transition tables by token.
#include <smd/recognition/token.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace smd::recognition {

namespace {

// Index of a non-zero sign triple in [0, 26): base-3 digits of (s + 1), skipping the all-zero 13.
int direction_index(int sx, int sy, int sz) {
    const int code = (sx + 1) * 9 + (sy + 1) * 3 + (sz + 1);
    return code < 13 ? code : code - 1;
}

std::array<int, 3> direction_signs(int index) {
    const int code = index < 13 ? index : index + 1;
    return {code / 9 - 1, (code / 3) % 3 - 1, code % 3 - 1};
}

struct Names {
    std::array<std::string, kTokenCount + 1> by_id;  // last one is "?"
    std::vector<std::pair<std::string, Token>> sorted;  // by name, for lookups
    Names() {
        for (std::size_t k = 0; k < 2; ++k) {
            for (std::size_t d = 0; d < kDirectionCount; ++d) {
                const auto s = direction_signs(static_cast<int>(d));
                std::string name = k == 0 ? "T" : "R";
                const char* axes = "XYZ";
                for (std::size_t a = 0; a < 3; ++a) {
                    if (s[a] == 0) continue;
                    name += s[a] < 0 ? "_N_" : "_";
                    name += axes[a];
                }
                by_id[k * kDirectionCount + d] = name;
            }
        }
        by_id[kStill] = "T_STILL";
        by_id[kTokenCount] = "?";
        for (int id = 0; id < kTokenCount; ++id)
            sorted.emplace_back(by_id[static_cast<std::size_t>(id)], static_cast<Token>(id));
        std::sort(sorted.begin(), sorted.end());
    }
};

const Names& names() {
    static const Names instance;
    return instance;
}

} // namespace

Token make_token(TokenKind kind, int sx, int sy, int sz) {
    if (kind == TokenKind::still) return kStill;
    if (sx == 0 && sy == 0 && sz == 0) throw std::invalid_argument("make_token: a direction needs a non-zero axis");
    const int base = kind == TokenKind::translation ? 0 : kDirectionCount;
    return static_cast<Token>(base + direction_index(sx, sy, sz));
}

TokenKind kind_of(Token token) noexcept {
    if (token == kStill) return TokenKind::still;
    return token < kDirectionCount ? TokenKind::translation : TokenKind::rotation;
}

std::array<int, 3> signs_of(Token token) noexcept {
    if (token >= kStill) return {0, 0, 0};
    return direction_signs(token % kDirectionCount);
}

const std::string& token_name(Token token) noexcept {
    return names().by_id[std::min<std::size_t>(token, kTokenCount)];
}

std::optional<Token> token_from_name(std::string_view name) noexcept {
    const auto& sorted = names().sorted;
    auto it = std::lower_bound(sorted.begin(), sorted.end(), name,
                               [](const auto& entry, std::string_view key) { return entry.first < key; });
    if (it != sorted.end() && it->first == name) return it->second;
    return std::nullopt;
}

std::optional<std::pair<Token, std::size_t>> token_prefix(std::string_view text) noexcept {
    std::optional<std::pair<Token, std::size_t>> best;
    for (const auto& [name, id] : names().sorted)
        if (text.substr(0, name.size()) == name && (!best || name.size() > best->second)) best = {{id, name.size()}};
    return best;
}

} // namespace smd::recognition
