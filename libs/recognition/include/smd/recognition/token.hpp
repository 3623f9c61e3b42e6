#pragma once
// Motion tokens (thesis §4.2.2, named as in docs/formats.md#action-library--smd-library1-libraryjson):
// 26 translation tokens, 26 rotation tokens and T_STILL.
// A token names the signs of the local axes a motion follows: T_ (translation) or R_ (rotation),
// then the non-zero axes in X, Y, Z order, each prefixed N_ when negative: T_Z, T_N_X_Z, R_X_N_Y_Z.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace smd::recognition {

// Dense id in [0, kTokenCount): translations 0..25, rotations 26..51, T_STILL 52.
using Token = std::uint8_t;

inline constexpr int kDirectionCount = 26;
inline constexpr int kTokenCount = 2 * kDirectionCount + 1;
inline constexpr Token kStill = static_cast<Token>(2 * kDirectionCount);

enum class TokenKind { translation, rotation, still };

// Axis signs (each −1, 0 or +1, not all 0) → token. Throws std::invalid_argument for (0, 0, 0).
Token make_token(TokenKind kind, int sx, int sy, int sz);
TokenKind kind_of(Token token) noexcept;
// Axis signs of a translation or rotation token; (0, 0, 0) for T_STILL.
std::array<int, 3> signs_of(Token token) noexcept;

// One emitted token with the samples it covers (inclusive indices into the track) and their times.
struct TokenEvent {
    Token token = kStill;
    std::size_t first = 0;
    std::size_t last = 0;
    double t0 = 0.0;
    double t1 = 0.0;
    friend bool operator==(const TokenEvent&, const TokenEvent&) = default;
};

// "T_N_X_Z"; the name of an id outside the alphabet is "?".
const std::string& token_name(Token token) noexcept;
// Exact name → token; nullopt when `name` is not one of the 53.
std::optional<Token> token_from_name(std::string_view name) noexcept;
// The longest token name at the start of `text` (so "T_YT_Z" reads as T_Y then T_Z); with its length.
std::optional<std::pair<Token, std::size_t>> token_prefix(std::string_view text) noexcept;

} // namespace smd::recognition
