// BVH reader and writer. Format: Biovision Hierarchy as described by Meredith & Maddock, "Motion
// Capture File Formats Explained" (Sheffield, 2001): a HIERARCHY of ROOT / JOINT / End Site blocks
// with OFFSET and CHANNELS, then MOTION with "Frames:", "Frame Time:" and one line of numbers per
// frame, the channels of every joint in file order.
//
// Decisions where the format is silent or implementations disagree (summary: docs/decisions.md#bvh):
//  - Rotation channels multiply in the listed order, applied to column vectors ("Zrotation Xrotation
//    Yrotation" is R = Rz·Rx·Ry); three.js's BVHLoader multiplies its quaternions in channel order and
//    Assimp's BVHLoader its matrices, the same product. Angles are degrees.
//  - Position channels replace the matching OFFSET component, as Assimp reads them; three.js adds them
//    to the offset instead — the two agree whenever such a joint has a zero OFFSET, as in the CMU and
//    Boxing files. The exporter writes the rest translation as OFFSET and absolute positions.
//  - End Sites become leaf joints named "<parent>_End", then "<parent>_End_2", … if that name is taken.
//  - Units: BVH declares none. An explicit scale (metres per file unit) wins; otherwise
//    guess_bvh_scale picks, from the rest pose's extent, the usual unit that makes a 1.7 m figure
//    (CMU cgspeed files are in inches / 0.45, Boxing_Toes in centimetres). It applies to OFFSETs and
//    position channels.
//  - Frame lines beyond the "Frames:" count are ignored with a warning (strict_frame_count makes them
//    an error): exporters get this off by one — Boxing_Toes.bvh declares 3069 frames and has 3070
//    lines — and three.js's loader also reads just the declared count. Fewer lines is an error.
//  - Every number must lie within ±1e9: no capture has larger values, and the bound keeps every later
//    sum finite (a corrupt file is reported rather than producing infinities).
//  - Export: numbers in the shortest decimal form that reads back to the same double. Euler angles
//    are extracted in each joint's channel order: three axes by the matrix method with the
//    gimbal-lock case (middle angle ±90°) putting the whole coupled rotation on the first axis; two
//    axes and one axis by their own exact solutions (so R_x(10°)·R_y(150°) stays expressible); a
//    rotation the channels cannot express is approximated, never rejected. Default layout: see
//    default_bvh_layout in bvh.hpp.
// The hierarchy is parsed with an explicit stack, never recursion, so deep files cannot overflow it.

#include "unique_name.hpp"

#include <smd/animation/bvh.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>
#include <smd/io.hpp>

#include <glm/common.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/vector_relational.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <unordered_map>

namespace smd::animation {

namespace {

// The bound on every number (with slack for the rounding of a scale and its inverse, so that what
// the writer produces from a file read with the same scale reads back).
constexpr double max_magnitude = 1e9 * (1.0 + 1e-9);
constexpr double degrees = 180.0 / std::numbers::pi;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front()))
        s.remove_prefix(1);
    while (!s.empty() && is_space(s.back()))
        s.remove_suffix(1);
    return s;
}

bool is_rotation(BvhChannel c) { return c >= BvhChannel::x_rotation; }
int axis_of(BvhChannel c) { return static_cast<int>(c) % 3; }

std::optional<BvhChannel> channel_named(std::string_view name) {
    static constexpr std::array<std::string_view, 6> names{"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<BvhChannel>(i);
    return std::nullopt;
}

glm::dvec3 unit_axis(int axis) {
    glm::dvec3 v(0.0);
    v[axis] = 1.0;
    return v;
}

struct Token {
    std::string_view text; // empty at the end of the input
    std::size_t line = 0;
    std::size_t column = 0;
};

// Whitespace-separated tokens with their place; the motion section is read line by line through
// rest_of_line / next_line on the same cursor.
class Scanner {
public:
    Scanner(std::string_view text, std::string source) : m_text(text), m_source(std::move(source)) {
        if (m_text.substr(0, 3) == "\xEF\xBB\xBF") m_pos = 3; // UTF-8 byte-order mark
    }

    Token next() {
        skip_space();
        Token token{{}, m_line, column()};
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && !is_space(m_text[m_pos]))
            ++m_pos;
        token.text = m_text.substr(start, m_pos - start);
        return token;
    }

    // The rest of the current line (without its newline), leaving the cursor at the newline.
    Token rest_of_line() {
        while (m_pos < m_text.size() && m_text[m_pos] != '\n' && is_space(m_text[m_pos]))
            ++m_pos;
        Token token{{}, m_line, column()};
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && m_text[m_pos] != '\n')
            ++m_pos;
        token.text = m_text.substr(start, m_pos - start);
        return token;
    }

    // The next whole line; false at the end of the input.
    bool next_line(Token& line) {
        if (m_pos >= m_text.size()) return false;
        if (m_text[m_pos] == '\n') {
            ++m_pos;
            ++m_line;
            m_line_start = m_pos;
            if (m_pos >= m_text.size()) return false;
        }
        line = rest_of_line();
        return true;
    }

    std::size_t line() const { return m_line; }

    [[noreturn]] void fail(std::size_t line, std::size_t column, const std::string& message) const {
        throw Error(Location{m_source, line, column, {}}, message);
    }
    [[noreturn]] void fail(const Token& at, const std::string& message) const { fail(at.line, at.column, message); }

    double number(const Token& token, const std::string& what) const {
        std::string_view s = token.text;
        if (s.empty()) fail(token, "file ends where " + what + " was expected");
        if (s.size() > 1 && s.front() == '+' && s[1] != '-') s.remove_prefix(1);
        double value = 0.0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (ec == std::errc::result_out_of_range)
            fail(token, what + " '" + std::string(token.text) + "' is out of range");
        if (ec != std::errc() || end != s.data() + s.size())
            fail(token, what + ": '" + std::string(token.text) + "' is not a number");
        if (!std::isfinite(value)) fail(token, what + ": non-finite number '" + std::string(token.text) + "'");
        if (std::abs(value) > max_magnitude) fail(token, what + ": '" + std::string(token.text) + "' is beyond ±1e9");
        return value;
    }

    std::size_t count(const Token& token, const std::string& what) const {
        std::size_t value = 0;
        const std::string_view s = token.text;
        if (s.empty()) fail(token, "file ends where " + what + " was expected");
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (ec != std::errc() || end != s.data() + s.size())
            fail(token, what + ": '" + std::string(s) + "' is not a non-negative integer");
        return value;
    }

private:
    void skip_space() {
        while (m_pos < m_text.size() && is_space(m_text[m_pos])) {
            if (m_text[m_pos] == '\n') {
                ++m_line;
                m_line_start = m_pos + 1;
            }
            ++m_pos;
        }
    }
    std::size_t column() const { return m_pos - m_line_start + 1; }

    std::string_view m_text;
    std::string m_source;
    std::size_t m_pos = 0;
    std::size_t m_line = 1;
    std::size_t m_line_start = 0;
};

struct OpenBlock {
    std::size_t joint = 0;
    std::size_t line = 0;
    bool has_offset = false;
    bool has_channels = false;
};

struct ParsedJoint {
    std::string name;
    int parent = -1;
    glm::dvec3 offset{0.0};
    BvhJointLayout layout;
    std::size_t line = 0;
};

std::string block_name(const ParsedJoint& joint, const std::vector<ParsedJoint>& joints) {
    if (!joint.layout.end_site) return "joint '" + joint.name + "'";
    return "the End Site of '" + joints[static_cast<std::size_t>(joint.parent)].name + "'";
}

std::string stem_of(const std::string& source) {
    const std::string stem = std::filesystem::path(source).stem().string();
    return stem.empty() ? std::string("bvh") : stem;
}

// HIERARCHY … up to and including the MOTION keyword.
std::vector<ParsedJoint> parse_hierarchy(Scanner& in) {
    const Token first = in.next();
    if (first.text != "HIERARCHY")
        in.fail(first, first.text.empty() ? "empty file (expected HIERARCHY)"
                                          : "expected HIERARCHY, found '" + std::string(first.text) + "'");
    std::vector<ParsedJoint> joints;
    std::vector<OpenBlock> open;
    std::unordered_map<std::string, std::size_t> names; // name → line

    auto begin_block = [&](const Token& keyword, bool end_site) {
        ParsedJoint joint;
        joint.line = keyword.line;
        joint.parent = open.empty() ? -1 : static_cast<int>(open.back().joint);
        joint.layout.end_site = end_site;
        bool brace = false;
        if (!end_site) {
            const Token rest = in.rest_of_line();
            std::string_view name = trim(rest.text);
            if (!name.empty() && name.back() == '{') {
                brace = true;
                name = trim(name.substr(0, name.size() - 1));
            }
            if (name.empty()) in.fail(keyword, std::string(keyword.text) + " has no name");
            if (name.find_first_of("{}") != std::string_view::npos)
                in.fail(rest, "joint name '" + std::string(name) + "' contains a brace");
            joint.name = std::string(name);
            const auto [it, inserted] = names.emplace(joint.name, keyword.line);
            if (!inserted)
                in.fail(keyword,
                        "joint name '" + joint.name + "' is used twice (also line " + std::to_string(it->second) + ")");
        }
        if (!brace) {
            const Token t = in.next();
            if (t.text != "{") {
                const std::string what = end_site ? "End Site" : std::string(keyword.text) + " " + joint.name;
                in.fail(t, t.text.empty() ? "file ends after " + what + " (missing '{')"
                                          : "expected '{' after " + what + ", found '" + std::string(t.text) + "'");
            }
        }
        open.push_back({joints.size(), keyword.line, false, false});
        joints.push_back(std::move(joint));
    };

    for (;;) {
        const Token t = in.next();
        if (t.text.empty()) {
            if (!open.empty())
                in.fail(t, "file ends inside " + block_name(joints[open.back().joint], joints) + " (missing '}')");
            in.fail(t, joints.empty() ? "file ends before the first ROOT" : "file ends before MOTION");
        }
        if (t.text == "ROOT") {
            if (!open.empty())
                in.fail(t, "ROOT inside " + block_name(joints[open.back().joint], joints) + " (missing '}'?)");
            begin_block(t, false);
        } else if (t.text == "JOINT" || t.text == "End") {
            const bool end_site = t.text == "End";
            if (end_site) {
                const Token site = in.next();
                if (site.text != "Site") in.fail(t, "unknown keyword 'End' (expected 'End Site')");
            }
            if (open.empty()) in.fail(t, std::string(end_site ? "End Site" : "JOINT") + " outside any ROOT");
            const ParsedJoint& parent = joints[open.back().joint];
            if (parent.layout.end_site) in.fail(t, "an End Site cannot have children");
            if (!open.back().has_offset) in.fail(t, block_name(parent, joints) + " has no OFFSET before its children");
            if (!open.back().has_channels)
                in.fail(t, block_name(parent, joints) + " has no CHANNELS before its children");
            begin_block(t, end_site);
        } else if (t.text == "OFFSET") {
            if (open.empty()) in.fail(t, "OFFSET outside any joint");
            OpenBlock& block = open.back();
            ParsedJoint& joint = joints[block.joint];
            if (block.has_offset) in.fail(t, block_name(joint, joints) + " has a second OFFSET");
            for (int axis = 0; axis < 3; ++axis)
                joint.offset[axis] = in.number(in.next(), "OFFSET value");
            block.has_offset = true;
        } else if (t.text == "CHANNELS") {
            if (open.empty()) in.fail(t, "CHANNELS outside any joint");
            OpenBlock& block = open.back();
            ParsedJoint& joint = joints[block.joint];
            if (joint.layout.end_site) in.fail(t, "an End Site has no CHANNELS");
            if (block.has_channels) in.fail(t, block_name(joint, joints) + " has a second CHANNELS");
            const Token n_token = in.next();
            const std::size_t n = in.count(n_token, "channel count");
            if (n > 6) in.fail(n_token, "channel count " + std::to_string(n) + " is more than 6");
            for (std::size_t i = 0; i < n; ++i) {
                const Token c = in.next();
                if (c.text.empty()) in.fail(c, "file ends inside CHANNELS");
                const std::optional<BvhChannel> channel = channel_named(c.text);
                if (!channel) in.fail(c, "unknown channel '" + std::string(c.text) + "'");
                if (std::find(joint.layout.channels.begin(), joint.layout.channels.end(), *channel) !=
                    joint.layout.channels.end())
                    in.fail(c, "channel '" + std::string(c.text) + "' is listed twice");
                joint.layout.channels.push_back(*channel);
            }
            block.has_channels = true;
        } else if (t.text == "}") {
            if (open.empty()) in.fail(t, "'}' without a matching '{'");
            const OpenBlock& block = open.back();
            const ParsedJoint& joint = joints[block.joint];
            if (!block.has_offset) in.fail(t, block_name(joint, joints) + " has no OFFSET");
            if (!joint.layout.end_site && !block.has_channels)
                in.fail(t, block_name(joint, joints) + " has no CHANNELS");
            open.pop_back();
        } else if (t.text == "MOTION") {
            if (!open.empty())
                in.fail(t, "MOTION inside " + block_name(joints[open.back().joint], joints) + " (missing '}')");
            if (joints.empty()) in.fail(t, "HIERARCHY has no ROOT");
            return joints;
        } else if (t.text == "{") {
            in.fail(t, "unexpected '{'");
        } else {
            in.fail(t, "unknown keyword '" + std::string(t.text) + "'");
        }
    }
}

// "Frames:" / "Frame Time:" accepting a detached colon ("Frames :").
void expect_label(Scanner& in, std::initializer_list<std::string_view> words) {
    std::size_t i = 0;
    for (const std::string_view word : words) {
        const Token t = in.next();
        const bool last = ++i == words.size();
        const std::string label = words.size() == 1 ? "Frames:" : "Frame Time:";
        if (last && t.text == std::string(word) + ":") return;
        if (t.text != word)
            in.fail(t, t.text.empty() ? "file ends where '" + label + "' was expected"
                                      : "expected '" + label + "', found '" + std::string(t.text) + "'");
        if (last) {
            const Token colon = in.next();
            if (colon.text != ":") in.fail(colon, "expected '" + label + "'");
        }
    }
}

double extent_of(const std::vector<ParsedJoint>& joints) {
    std::vector<glm::dvec3> world(joints.size());
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const int parent = joints[j].parent;
        world[j] = joints[j].offset + (parent < 0 ? glm::dvec3(0.0) : world[static_cast<std::size_t>(parent)]);
        lo = glm::min(lo, world[j]);
        hi = glm::max(hi, world[j]);
    }
    const glm::dvec3 size = hi - lo;
    return std::max({size.x, size.y, size.z});
}

glm::dquat rotation_of(const std::vector<BvhChannel>& channels, const double* values) {
    glm::dquat q(1.0, 0.0, 0.0, 0.0);
    for (std::size_t c = 0; c < channels.size(); ++c)
        if (is_rotation(channels[c])) q = q * glm::angleAxis(values[c] / degrees, unit_axis(axis_of(channels[c])));
    return glm::normalize(q);
}

// --- writing ---------------------------------------------------------------------------------

void append_number(std::string& out, double value) {
    if (value == 0.0) value = 0.0; // no "-0"
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, ec == std::errc() ? end : buffer);
}

double wrap_angle(double a) {
    if (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
    if (a < -std::numbers::pi) a += 2.0 * std::numbers::pi;
    return a;
}

double quat_axis(const glm::dquat& q, int axis) { return axis == 0 ? q.x : axis == 1 ? q.y : q.z; }

// The angle of a rotation about one axis (exact when q is such a rotation; its twist otherwise).
double twist_angle(const glm::dquat& q, int axis) { return wrap_angle(2.0 * std::atan2(quat_axis(q, axis), q.w)); }

// Angles (radians) a, b, c with R = R_i(a)·R_j(b)·R_k(c) for distinct axes i, j, k.
std::array<double, 3> euler_angles(const glm::dquat& q, int i, int j, int k) {
    const glm::dmat3 m = glm::mat3_cast(q);
    auto at = [&m](int row, int col) { return m[col][row]; }; // GLM is column-major
    const bool cyclic = (j == (i + 1) % 3) && (k == (j + 1) % 3);
    const double s = cyclic ? 1.0 : -1.0;
    const double cos_b = std::hypot(at(i, i), at(i, j));
    const double b = std::atan2(s * at(i, k), cos_b);
    // Each of a and c comes from a pair of entries scaled by cos b, so its error grows as eps / cos b;
    // below √eps the locked branch is more accurate (its error is about cos b).
    if (cos_b > 1e-8) return {std::atan2(-s * at(j, k), at(k, k)), b, std::atan2(-s * at(i, j), at(i, i))};
    const glm::dquat rest = q * glm::angleAxis(-b, unit_axis(j)); // ≈ R_i(a)
    return {twist_angle(rest, i), b, 0.0};
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Angles (radians) a, b with R = R_i(a)·R_j(b), i ≠ j. Not the three-axis extraction with its last
// angle dropped: that one keeps its middle angle within ±90°, so a pose like R_i(10°)·R_j(150°) would
// come out as (190°, 30°, 180°) and lose the third. Here R e_j = R_i(a) e_j fixes a, then R_i(−a)·R
// is the rotation about j.
std::array<double, 2> two_axis_angles(const glm::dquat& q, int i, int j) {
    const int k = 3 - i - j;
    const double s = j == (i + 1) % 3 ? 1.0 : -1.0;
    glm::dvec3 e(0.0);
    e[j] = 1.0;
    const glm::dvec3 r = q * e; // = cos a·e_j + s·sin a·e_k
    const double a = std::atan2(s * r[k], r[j]);
    return {a, twist_angle(glm::angleAxis(-a, unit_axis(i)) * q, j)};
}

// The rotation channel angles (degrees) of one joint for a local rotation, in channel order.
void rotation_values(const std::vector<BvhChannel>& channels, const glm::dquat& rotation, std::array<double, 6>& out) {
    std::array<int, 3> order{};
    std::size_t n = 0;
    for (BvhChannel c : channels)
        if (is_rotation(c)) order[n++] = axis_of(c);
    if (n == 0) return;
    const glm::dquat q = glm::normalize(rotation);
    std::array<double, 3> angles{};
    if (n == 1) {
        angles[0] = twist_angle(q, order[0]);
    } else if (n == 2) {
        const std::array<double, 2> ab = two_axis_angles(q, order[0], order[1]);
        angles = {ab[0], ab[1], 0.0};
    } else {
        angles = euler_angles(q, order[0], order[1], order[2]);
    }
    std::size_t r = 0;
    for (std::size_t c = 0; c < channels.size(); ++c)
        if (is_rotation(channels[c])) out[c] = angles[r++] * degrees;
}

void validate_name(const std::string& name, const Skeleton& skeleton, std::size_t j) {
    const bool ok =
        !name.empty() && trim(name).size() == name.size() && name.find_first_of("{}\n") == std::string::npos;
    if (!ok)
        throw Error(Location{{}, {}, {}, "skeleton '" + skeleton.name + "', joint " + std::to_string(j)},
                    "joint name '" + name + "' cannot be written to BVH (empty, braces, newline or outer spaces)");
}

void validate_layout(const Skeleton& skeleton, const std::vector<BvhJointLayout>& layout,
                     const std::vector<std::vector<std::size_t>>& children) {
    if (layout.size() != skeleton.size())
        throw Error(Location{{}, {}, {}, "skeleton '" + skeleton.name + "'"},
                    "BVH layout has " + std::to_string(layout.size()) + " entries for " +
                        std::to_string(skeleton.size()) + " joints");
    for (std::size_t j = 0; j < layout.size(); ++j) {
        const Location loc{{}, {}, {}, "skeleton '" + skeleton.name + "', joint '" + skeleton.joints[j].name + "'"};
        const BvhJointLayout& l = layout[j];
        if (l.end_site && (skeleton.joints[j].parent < 0 || !children[j].empty() || !l.channels.empty()))
            throw Error(loc, "an End Site must be a leaf with a parent and no channels");
        if (l.channels.size() > 6) throw Error(loc, "more than 6 BVH channels");
        for (std::size_t c = 0; c < l.channels.size(); ++c)
            if (std::find(l.channels.begin() + static_cast<std::ptrdiff_t>(c) + 1, l.channels.end(), l.channels[c]) !=
                l.channels.end())
                throw Error(loc, std::string("channel ") + to_string(l.channels[c]) + " is listed twice");
    }
}

} // namespace

const char* to_string(BvhChannel channel) noexcept {
    switch (channel) {
    case BvhChannel::x_position: return "Xposition";
    case BvhChannel::y_position: return "Yposition";
    case BvhChannel::z_position: return "Zposition";
    case BvhChannel::x_rotation: return "Xrotation";
    case BvhChannel::y_rotation: return "Yrotation";
    case BvhChannel::z_rotation: return "Zrotation";
    }
    return "?";
}

double guess_bvh_scale(double extent) {
    if (!(extent > 0.0) || !std::isfinite(extent)) return 0.01;
    constexpr std::array<double, 5> units{1.0, 0.01, 0.001, 0.0254, 0.0254 / 0.45};
    double best = 0.01, best_error = std::numeric_limits<double>::infinity();
    for (const double unit : units) {
        const double error = std::abs(std::log(extent * unit / 1.7));
        if (error < best_error) {
            best = unit;
            best_error = error;
        }
    }
    return best;
}

BvhDocument parse_bvh(std::string_view text, const std::string& source, const BvhReadOptions& options) {
    Scanner in(text, source);
    std::vector<ParsedJoint> joints = parse_hierarchy(in);

    BvhDocument doc;
    expect_label(in, {"Frames"});
    const Token frames_token = in.next();
    doc.frame_count = in.count(frames_token, "frame count");
    expect_label(in, {"Frame", "Time"});
    const Token time_token = in.next();
    doc.frame_time = in.number(time_token, "frame time");
    if (!(doc.frame_time > 0.0))
        in.fail(time_token, "frame time must be positive (found " + std::string(time_token.text) + ")");
    if (doc.frame_time < 1e-9) // its inverse, the clip's rate, must stay a sensible finite number
        in.fail(time_token, "frame time " + std::string(time_token.text) + " is below one nanosecond");
    if (const Token after = in.rest_of_line(); !trim(after.text).empty())
        in.fail(after, "unexpected '" + std::string(trim(after.text)) + "' after the frame time");

    std::size_t channel_total = 0;
    for (const ParsedJoint& joint : joints)
        channel_total += joint.layout.channels.size();
    std::vector<double> values;
    values.reserve(std::min<std::size_t>(doc.frame_count, 1u << 16) * channel_total);
    std::size_t frames = 0, extra_lines = 0, first_extra = 0;
    Token line;
    while (in.next_line(line)) {
        std::string_view rest = line.text;
        if (trim(rest).empty()) continue;
        if (frames == doc.frame_count) {
            if (options.strict_frame_count)
                in.fail(line.line, 1,
                        "more frame lines than the declared 'Frames: " + std::to_string(doc.frame_count) + "'");
            if (extra_lines++ == 0) first_extra = line.line;
            continue;
        }
        std::size_t count = 0;
        std::size_t column = line.column;
        while (!rest.empty()) {
            std::size_t skip = 0;
            while (skip < rest.size() && is_space(rest[skip]))
                ++skip;
            rest.remove_prefix(skip);
            column += skip;
            if (rest.empty()) break;
            std::size_t len = 0;
            while (len < rest.size() && !is_space(rest[len]))
                ++len;
            const Token value{rest.substr(0, len), line.line, column};
            if (count < channel_total)
                values.push_back(
                    in.number(value, "frame " + std::to_string(frames) + ", value " + std::to_string(count)));
            ++count;
            rest.remove_prefix(len);
            column += len;
        }
        if (count != channel_total)
            in.fail(line.line, 1,
                    "frame " + std::to_string(frames) + " has " + std::to_string(count) +
                        " values, the hierarchy has " + std::to_string(channel_total) + " channels");
        ++frames;
    }
    if (frames != doc.frame_count)
        in.fail(in.line(), 1,
                "file ends after " + std::to_string(frames) + " of the " + std::to_string(doc.frame_count) +
                    " frames declared by 'Frames:' (line " + std::to_string(frames_token.line) + ")");

    if (extra_lines > 0)
        doc.warnings.push_back(format_location(Location{source, first_extra, {}, {}}) + ": " +
                               std::to_string(extra_lines) + " frame line(s) after the " +
                               std::to_string(doc.frame_count) + " declared by 'Frames:' ignored");

    if (options.scale && !(*options.scale > 0.0 && std::isfinite(*options.scale)))
        throw Error(Location{source, {}, {}, {}}, "BVH scale must be a positive number of metres per unit");
    doc.scale = options.scale ? *options.scale : guess_bvh_scale(extent_of(joints));

    // End Site names, after every real joint name is known.
    std::set<std::string> used;
    for (const ParsedJoint& joint : joints)
        if (!joint.layout.end_site) used.insert(joint.name);
    for (ParsedJoint& joint : joints)
        if (joint.layout.end_site)
            joint.name = unique_name(joints[static_cast<std::size_t>(joint.parent)].name + "_End", used);

    const std::string stem = stem_of(source);
    doc.skeleton.name = stem;
    doc.clip.name = stem;
    std::vector<double> times(doc.frame_count);
    for (std::size_t f = 0; f < doc.frame_count; ++f)
        times[f] = static_cast<double>(f) * doc.frame_time;
    std::size_t first_channel = 0;
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const ParsedJoint& parsed = joints[j];
        Joint joint;
        joint.name = parsed.name;
        joint.parent = parsed.parent;
        joint.rest.translation = parsed.offset * doc.scale;
        doc.skeleton.joints.push_back(joint);
        doc.layout.push_back(parsed.layout);

        const std::vector<BvhChannel>& channels = parsed.layout.channels;
        const bool has_rotation = std::any_of(channels.begin(), channels.end(), is_rotation);
        const bool has_position =
            std::any_of(channels.begin(), channels.end(), [](BvhChannel c) { return !is_rotation(c); });
        if (has_rotation || has_position) {
            RawJointTrack track;
            track.joint = j;
            if (has_rotation) track.rotation.times = times;
            if (has_position) track.translation.times = times;
            for (std::size_t f = 0; f < doc.frame_count; ++f) {
                const double* v = values.data() + f * channel_total + first_channel;
                if (has_rotation) track.rotation.values.push_back(rotation_of(channels, v));
                if (has_position) {
                    glm::dvec3 p = joint.rest.translation;
                    for (std::size_t c = 0; c < channels.size(); ++c)
                        if (!is_rotation(channels[c])) p[axis_of(channels[c])] = v[c] * doc.scale;
                    track.translation.values.push_back(p);
                }
            }
            doc.clip.tracks.push_back(std::move(track));
        }
        first_channel += channels.size();
    }
    doc.skeleton.validate();
    compute_inverse_bind_matrices(doc.skeleton);
    return doc;
}

BvhDocument read_bvh(const std::string& path, const BvhReadOptions& options) {
    return parse_bvh(read_text(path), display_name(path), options);
}

Clip to_clip(const BvhDocument& document) {
    Clip clip(document.clip.name, document.skeleton.size(), std::max<std::size_t>(document.frame_count, 1),
              1.0 / document.frame_time);
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        for (std::size_t j = 0; j < clip.joint_count(); ++j)
            clip.at(f, j) = document.skeleton.joints[j].rest;
    for (const RawJointTrack& track : document.clip.tracks) {
        for (std::size_t f = 0; f < track.rotation.values.size() && f < clip.frame_count(); ++f)
            clip.at(f, track.joint).rotation = track.rotation.values[f];
        for (std::size_t f = 0; f < track.translation.values.size() && f < clip.frame_count(); ++f)
            clip.at(f, track.joint).translation = track.translation.values[f];
    }
    return clip;
}

std::vector<BvhJointLayout> default_bvh_layout(const Skeleton& skeleton, const Clip& clip) {
    using C = BvhChannel;
    const std::vector<C> rotations{C::z_rotation, C::x_rotation, C::y_rotation};
    const std::vector<C> all{C::x_position, C::y_position, C::z_position, C::z_rotation, C::x_rotation, C::y_rotation};
    std::vector<bool> has_children(skeleton.size(), false);
    for (const Joint& joint : skeleton.joints)
        if (joint.parent >= 0) has_children[static_cast<std::size_t>(joint.parent)] = true;
    std::vector<BvhJointLayout> layout(skeleton.size());
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        const glm::dvec3 rest = skeleton.joints[j].rest.translation;
        bool moves = false, turns = false;
        for (std::size_t f = 0; f < clip.frame_count() && j < clip.joint_count(); ++f) {
            const Transform& t = clip.at(f, j);
            moves = moves || glm::length(t.translation - rest) > 1e-9;
            turns = turns || 2.0 * std::acos(std::min(1.0, std::abs(glm::normalize(t.rotation).w))) > 1e-9;
        }
        if (skeleton.joints[j].parent < 0 || moves)
            layout[j].channels = all;
        else if (!has_children[j] && !turns)
            layout[j].end_site = true;
        else
            layout[j].channels = rotations;
    }
    return layout;
}

std::string format_bvh(const Skeleton& skeleton, const Clip& clip, const BvhWriteOptions& options) {
    skeleton.validate();
    const Location where{{}, {}, {}, "animation '" + clip.name + "'"};
    if (clip.joint_count() != skeleton.size())
        throw Error(where, "clip has " + std::to_string(clip.joint_count()) + " joints, the skeleton " +
                               std::to_string(skeleton.size()));
    if (!(clip.rate_hz > 0.0) || !std::isfinite(clip.rate_hz)) throw Error(where, "clip rate must be positive");
    if (!(options.scale > 0.0) || !std::isfinite(options.scale))
        throw Error(where, "BVH scale must be a positive number of metres per unit");
    std::vector<std::vector<std::size_t>> children(skeleton.size());
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
        validate_name(skeleton.joints[j].name, skeleton, j);
        if (skeleton.joints[j].parent >= 0) children[static_cast<std::size_t>(skeleton.joints[j].parent)].push_back(j);
    }
    const std::vector<BvhJointLayout> layout =
        options.layout.empty() ? default_bvh_layout(skeleton, clip) : options.layout;
    validate_layout(skeleton, layout, children);

    // Depth-first file order (the skeleton is only parents-first), with an explicit stack.
    std::string out = "HIERARCHY\n";
    std::vector<std::size_t> order;
    order.reserve(skeleton.size());
    struct Step {
        std::size_t joint;
        std::size_t depth;
        bool close;
    };
    std::vector<Step> stack;
    for (std::size_t j = skeleton.size(); j-- > 0;)
        if (skeleton.joints[j].parent < 0) stack.push_back({j, 0, false});
    while (!stack.empty()) {
        const Step step = stack.back();
        stack.pop_back();
        const std::string indent(step.depth, '\t');
        if (step.close) {
            out += indent + "}\n";
            continue;
        }
        const Joint& joint = skeleton.joints[step.joint];
        const BvhJointLayout& l = layout[step.joint];
        const glm::dvec3 offset = joint.rest.translation / options.scale;
        if (!finite(offset) || glm::any(glm::greaterThan(glm::abs(offset), glm::dvec3(max_magnitude))))
            throw Error(Location{{}, {}, {}, "joint '" + joint.name + "'"},
                        "rest translation is not finite or beyond ±1e9 file units");
        if (l.end_site)
            out += indent + "End Site\n";
        else
            out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n";
        out += indent + "{\n" + indent + "\tOFFSET";
        for (int axis = 0; axis < 3; ++axis) {
            out += ' ';
            append_number(out, offset[axis]);
        }
        out += '\n';
        if (!l.end_site) {
            out += indent + "\tCHANNELS " + std::to_string(l.channels.size());
            for (BvhChannel c : l.channels)
                out += std::string(" ") + to_string(c);
            out += '\n';
            order.push_back(step.joint);
        }
        stack.push_back({step.joint, step.depth, true});
        const std::vector<std::size_t>& kids = children[step.joint];
        for (auto it = kids.rbegin(); it != kids.rend(); ++it)
            stack.push_back({*it, step.depth + 1, false});
    }

    std::size_t channel_total = 0;
    for (std::size_t j : order)
        channel_total += layout[j].channels.size();
    // A hierarchy without channels has nothing to say per frame (and an empty frame line would read
    // as a blank one): it is written with no frames.
    const std::size_t frames = channel_total == 0 ? 0 : clip.frame_count();
    out += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: ";
    append_number(out, 1.0 / clip.rate_hz);
    out += '\n';
    std::array<double, 6> values{};
    for (std::size_t f = 0; f < frames; ++f) {
        bool first = true;
        for (std::size_t j : order) {
            const std::vector<BvhChannel>& channels = layout[j].channels;
            if (channels.empty()) continue;
            const Transform& t = clip.at(f, j);
            const glm::dvec3 p = t.translation / options.scale;
            if (!finite(p) || !std::isfinite(glm::dot(t.rotation, t.rotation)) ||
                glm::dot(t.rotation, t.rotation) == 0.0)
                throw Error(Location{{},
                                     {},
                                     {},
                                     "animation '" + clip.name + "', frame " + std::to_string(f) + ", joint '" +
                                         skeleton.joints[j].name + "'"},
                            "transform is not finite");
            rotation_values(channels, t.rotation, values);
            for (std::size_t c = 0; c < channels.size(); ++c) {
                if (!is_rotation(channels[c])) values[c] = p[axis_of(channels[c])];
                if (std::abs(values[c]) > max_magnitude)
                    throw Error(Location{{},
                                         {},
                                         {},
                                         "animation '" + clip.name + "', frame " + std::to_string(f) + ", joint '" +
                                             skeleton.joints[j].name + "'"},
                                "value beyond ±1e9 file units");
                if (!first) out += ' ';
                first = false;
                append_number(out, values[c]);
            }
        }
        out += '\n';
    }
    return out;
}

void write_bvh(const Skeleton& skeleton, const Clip& clip, const std::string& path, const BvhWriteOptions& options) {
    write_text_atomic(path, format_bvh(skeleton, clip, options));
}

} // namespace smd::animation
