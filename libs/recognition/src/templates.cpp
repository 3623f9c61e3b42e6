// The template check (templates.hpp): DTW of a segment's normalized path against the example paths a
// learned action keeps. The paths follow the $-family of gesture recognizers (resample by path
// length, translate, scale), in 3-D and in the prop's frame, compared by DTW rather than point to
// point so that people who slow down at different places still align.
#include <smd/recognition/templates.hpp>

#include "dtw.hpp"

#include <smd/error.hpp>
#include <smd/rotation.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smd::recognition {

namespace {

constexpr double kNoExtent = 1e-9;
constexpr int kAlignmentRounds = 4;  // rotation fits after the first matching, at most

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::array<double, 6> point_of(const glm::dvec3& p, const glm::dvec3& r) { return {p.x, p.y, p.z, r.x, r.y, r.z}; }

double point_distance(const TemplatePoint& a, const TemplatePoint& b) {
    double sum = 0.0;
    for (std::size_t c = 0; c < 6; ++c) {
        const double d = a[c] - b[c];
        sum += d * d;
    }
    return std::sqrt(sum);
}

// Re-centres the points and scales them to an RMS distance of 1 from their centre (positions and
// rotations together: both are already in comparable units). False when they have no extent.
bool normalize(TemplatePath& path) {
    TemplatePoint mean{};
    for (const TemplatePoint& p : path)
        for (std::size_t c = 0; c < 6; ++c) mean[c] += p[c];
    for (double& c : mean) c /= static_cast<double>(path.size());
    double sum = 0.0;
    for (TemplatePoint& p : path)
        for (std::size_t c = 0; c < 6; ++c) {
            p[c] -= mean[c];
            sum += p[c] * p[c];
        }
    const double rms = std::sqrt(sum / static_cast<double>(path.size()));
    if (!(rms > kNoExtent)) return false;
    for (TemplatePoint& p : path)
        for (double& c : p) c /= rms;
    return true;
}

} // namespace

void TemplateParams::validate() const {
    if (points < 3 || points > kMaxTemplatePoints)
        throw Error("template points must be 3 to " + std::to_string(kMaxTemplatePoints) + ", got " +
                    std::to_string(points));
    if (!(std::isfinite(rotation_weight) && rotation_weight >= 0.0))
        throw Error("template rotation_weight must be a finite number ≥ 0");
    if (!(finite_positive(band) && band <= 1.0)) throw Error("template band must be in (0, 1]");
    if (!(std::isfinite(max_rotation) && max_rotation >= 0.0 && max_rotation <= 3.15))
        throw Error("template max_rotation must be in [0, π] radians");
    if (!finite_positive(accept)) throw Error("template accept distance must be positive");
    if (!finite_positive(strict)) throw Error("template strict distance must be positive");
    if (!(finite_positive(exact_margin) && exact_margin <= 1.0)) throw Error("template exact_margin must be in (0, 1]");
    if (!(std::isfinite(bridge_seconds) && bridge_seconds >= 0.0)) throw Error("template bridge_seconds must be >= 0");
}

std::optional<TemplatePath> template_path(const Track& track, std::size_t first, std::size_t last,
                                          const TemplateParams& params) {
    if (first > last || last >= track.size())
        throw Error("template path: samples " + std::to_string(first) + " to " + std::to_string(last) +
                    " are not inside the track's " + std::to_string(track.size()));
    if (params.points < 3 || params.points > kMaxTemplatePoints)
        throw Error("template path: 3 to " + std::to_string(kMaxTemplatePoints) + " points, got " +
                    std::to_string(params.points));
    if (!(std::isfinite(params.rotation_weight) && params.rotation_weight >= 0.0))
        throw Error("template path: rotation_weight must be a finite number >= 0");
    const std::size_t n = last - first + 1;
    if (n < 2) return std::nullopt;

    // Mean orientation, sign-aligned to the first.
    glm::dquat sum{0.0, 0.0, 0.0, 0.0};
    glm::dvec3 centre{0.0};
    const glm::dquat q0 = track.samples[first].q;
    for (std::size_t i = first; i <= last; ++i) {
        glm::dquat q = track.samples[i].q;
        if (glm::dot(q, q0) < 0.0) q = -q;
        sum += q;
        centre += track.samples[i].p;
    }
    centre /= static_cast<double>(n);
    const double norm = glm::length(sum);
    const glm::dquat mean = norm > kNoExtent ? sum / norm : q0;
    const glm::dquat inverse = glm::conjugate(mean);

    std::vector<glm::dvec3> position(n), rotation(n);
    double spread = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const Sample& s = track.samples[first + k];
        position[k] = inverse * (s.p - centre);
        spread += glm::dot(position[k], position[k]);
        rotation[k] = rotation_vector(inverse * s.q) * params.rotation_weight;
    }
    const double size = std::sqrt(spread / static_cast<double>(n));
    if (size > kNoExtent)
        for (glm::dvec3& p : position) p /= size;
    else
        for (glm::dvec3& p : position) p = glm::dvec3{0.0};

    // Length along the path, positions and rotations together.
    std::vector<double> along(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
        const glm::dvec3 dp = position[k] - position[k - 1], dr = rotation[k] - rotation[k - 1];
        along[k] = along[k - 1] + std::sqrt(glm::dot(dp, dp) + glm::dot(dr, dr));
    }
    if (!(along.back() > kNoExtent)) return std::nullopt;

    TemplatePath path(params.points);
    std::size_t k = 0;
    for (std::size_t j = 0; j < params.points; ++j) {
        const double at = along.back() * static_cast<double>(j) / static_cast<double>(params.points - 1);
        while (k + 2 < n && along[k + 1] < at) ++k;
        const double span = along[k + 1] - along[k];
        const double u = span > 0.0 ? std::clamp((at - along[k]) / span, 0.0, 1.0) : 0.0;
        path[j] = point_of(position[k] + u * (position[k + 1] - position[k]),
                           rotation[k] + u * (rotation[k + 1] - rotation[k]));
    }
    if (!normalize(path)) return std::nullopt;
    return path;
}

namespace {

// DTW of a and b (rules in the header) with the matched pairs when `pairs` is given.
double dtw(const TemplatePath& a, const TemplatePath& b, double band,
           std::vector<std::pair<std::size_t, std::size_t>>* pairs) {
    const std::size_t n = a.size(), m = b.size(), longer = std::max(n, m);
    // The band is measured along the diagonal, so paths of different lengths still meet at the end.
    const double w = std::max(1.0, band * static_cast<double>(longer)) +
                     std::abs(static_cast<double>(n) - static_cast<double>(m));
    const detail::DtwTable table =
        detail::dtw_table(n, m, w, [&](std::size_t i, std::size_t j) { return point_distance(a[i], b[j]); });
    if (pairs) {
        pairs->clear();
        table.backtrack([&](std::size_t i, std::size_t j) { pairs->emplace_back(i, j); });
    }
    return table.total() / static_cast<double>(longer);
}

// The rotation R (a unit quaternion) that minimizes Σ |R a_i − b_j|² over the matched pairs, both
// 3-vectors of a point (position and rotation vector) rotated alike: Horn's closed form (1987), the
// largest eigenvector of his symmetric 4 × 4 matrix, by power iteration on the matrix shifted to be
// positive definite.
glm::dquat best_rotation(const TemplatePath& a, const TemplatePath& b,
                         const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
    double s[3][3] = {};
    for (const auto& [i, j] : pairs)
        for (std::size_t half = 0; half < 6; half += 3)
            for (std::size_t r = 0; r < 3; ++r)
                for (std::size_t c = 0; c < 3; ++c) s[r][c] += a[i][half + r] * b[j][half + c];
    const double sxx = s[0][0], sxy = s[0][1], sxz = s[0][2], syx = s[1][0], syy = s[1][1], syz = s[1][2],
                 szx = s[2][0], szy = s[2][1], szz = s[2][2];
    const double n[4][4] = {{sxx + syy + szz, syz - szy, szx - sxz, sxy - syx},
                            {syz - szy, sxx - syy - szz, sxy + syx, szx + sxz},
                            {szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy},
                            {sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz}};
    double shift = 0.0;
    for (const auto& row : n)
        for (const double v : row) shift += std::abs(v);
    double q[4] = {1.0, 0.0, 0.0, 0.0};
    for (int iteration = 0; iteration < 100; ++iteration) {
        double next[4] = {};
        for (std::size_t r = 0; r < 4; ++r) {
            next[r] = shift * q[r];
            for (std::size_t c = 0; c < 4; ++c) next[r] += n[r][c] * q[c];
        }
        const double norm = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2] + next[3] * next[3]);
        if (!(norm > 0.0)) return glm::dquat{1.0, 0.0, 0.0, 0.0};
        double change = 0.0;
        for (std::size_t r = 0; r < 4; ++r) {
            change += std::abs(next[r] / norm - q[r]);
            q[r] = next[r] / norm;
        }
        if (change < 1e-12) break;
    }
    return glm::dquat{q[0], q[1], q[2], q[3]};
}

TemplatePath rotated(const TemplatePath& path, const glm::dquat& rotation) {
    TemplatePath out(path.size());
    for (std::size_t k = 0; k < path.size(); ++k) {
        const glm::dvec3 p = rotation * glm::dvec3{path[k][0], path[k][1], path[k][2]};
        const glm::dvec3 r = rotation * glm::dvec3{path[k][3], path[k][4], path[k][5]};
        out[k] = point_of(p, r);
    }
    return out;
}

} // namespace

double template_distance(const TemplatePath& a, const TemplatePath& b, double band, double max_rotation) {
    if (a.empty() || b.empty()) throw Error("template distance: empty path");
    if (!(band > 0.0 && band <= 1.0)) throw Error("template distance: band must be in (0, 1]");
    if (!(std::isfinite(max_rotation) && max_rotation >= 0.0)) throw Error("template distance: bad max_rotation");
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    double best = dtw(a, b, band, max_rotation > 0.0 ? &pairs : nullptr);
    if (!(max_rotation > 0.0)) return best;
    // Match, rotate, match again: the first matching already bends to make up for part of a turn,
    // so one rotation fitted to it finds only part of the turn; a few rounds reach it.
    glm::dquat total{1.0, 0.0, 0.0, 0.0};
    for (int round = 0; round < kAlignmentRounds; ++round) {
        glm::dquat next = best_rotation(rotated(a, total), b, pairs) * total;
        if (next.w < 0.0) next = -next;
        const double angle = 2.0 * std::acos(std::clamp(next.w, -1.0, 1.0));
        if (angle > max_rotation) next = glm::slerp(glm::dquat{1.0, 0.0, 0.0, 0.0}, next, max_rotation / angle);
        std::vector<std::pair<std::size_t, std::size_t>> next_pairs;
        const double d = dtw(rotated(a, next), b, band, &next_pairs);
        if (!(d < best - 1e-12)) break;
        best = d;
        total = next;
        pairs.swap(next_pairs);
    }
    return best;
}

double nearest_template(const TemplatePath& path, const ActionSpec& action, const TemplateParams& params) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : action.templates)
        best = std::min(best, template_distance(path, t, params.band, params.max_rotation));
    return best;
}

void apply_templates(const Track& track, const Library& library, std::vector<ActionSegment>& segments,
                     const TemplateParams& params, const std::string& idle_action) {
    params.validate();
    if (!params.enabled || segments.empty()) return;
    std::vector<const ActionSpec*> templated;
    for (const ActionSpec& a : library.actions)
        if (!a.templates.empty()) templated.push_back(&a);
    if (templated.empty()) return;
    const auto has_templates = [&](const std::string& name) {
        return std::any_of(templated.begin(), templated.end(), [&](const ActionSpec* a) { return a->name == name; });
    };

    // Nearest templated action of samples [first, last] and its distance (none without a path).
    const auto nearest = [&](std::size_t first, std::size_t last) -> std::pair<const ActionSpec*, double> {
        const auto path = template_path(track, first, last, params);
        if (!path) return {nullptr, 0.0};
        const ActionSpec* best = nullptr;
        double distance = std::numeric_limits<double>::infinity();
        for (const ActionSpec* a : templated) {
            const double d = nearest_template(*path, *a, params);
            if (d < distance) {
                distance = d;
                best = a;
            }
        }
        return {best, distance};
    };
    const auto distance_to = [&](std::size_t first, std::size_t last, const std::string& name) {
        const auto path = template_path(track, first, last, params);
        for (const ActionSpec* a : templated)
            if (a->name == name && path) return nearest_template(*path, *a, params);
        return std::numeric_limits<double>::infinity();
    };

    // Whether segments [begin, end) should be re-read as `best` at distance d.
    const auto rereads = [&](std::size_t begin, std::size_t end, const ActionSpec* best, double d) {
        if (best == nullptr) return false;
        if (end - begin == 1) {
            const ActionSegment& s = segments[begin];
            if (s.action == best->name) return false;
            if (s.match == MatchKind::exact) {
                if (!has_templates(s.action)) return false;
                return d <= params.accept && d < params.exact_margin * distance_to(s.first, s.last, s.action);
            }
        }
        bool all_templated = true, any_known = false;
        for (std::size_t i = begin; i < end; ++i) {
            const ActionSegment& s = segments[i];
            if (s.match == MatchKind::unknown || s.action == idle_action) continue;
            any_known = true;
            if (has_templates(s.action)) continue;
            if (s.match == MatchKind::exact) return false;  // an exact hand-written action stays
            all_templated = false;
        }
        return d <= (all_templated && any_known ? params.accept : params.strict);
    };
    const auto merged = [&](std::size_t begin, std::size_t end, const ActionSpec& action, double d) {
        ActionSegment out = segments[begin];
        out.action = action.name;
        out.last = segments[end - 1].last;
        out.t1 = segments[end - 1].t1;
        out.match = MatchKind::approximate;
        out.distance = d;
        for (std::size_t i = begin + 1; i < end; ++i)
            if (!segments[i].tokens.empty())
                out.tokens += (out.tokens.empty() ? "" : " ") + segments[i].tokens;
        return out;
    };

    // A span between Idle segments: the whole, else each of its non-exact segments alone.
    const auto check_span = [&](std::size_t i, std::size_t end, std::vector<ActionSegment>& out) {
        const auto [best, d] = nearest(segments[i].first, segments[end - 1].last);
        if (rereads(i, end, best, d)) {
            out.push_back(merged(i, end, *best, d));
            return;
        }
        for (std::size_t k = i; k < end; ++k) {
            const ActionSegment& s = segments[k];
            if (end - i > 1 && s.match != MatchKind::exact) {
                const auto [one, e] = nearest(s.first, s.last);
                if (rereads(k, k + 1, one, e)) {
                    out.push_back(merged(k, k + 1, *one, e));
                    continue;
                }
            }
            out.push_back(s);
        }
    };
    const auto idle = [&](std::size_t k) { return segments[k].action == idle_action; };
    const auto brief = [&](std::size_t k) { return segments[k].t1 - segments[k].t0 < params.bridge_seconds; };

    std::vector<ActionSegment> out;
    out.reserve(segments.size());
    std::size_t i = 0;
    while (i < segments.size()) {
        if (idle(i)) {
            out.push_back(segments[i++]);
            continue;
        }
        // The motion from here across brief Idle segments (a hesitation inside one gesture), to the
        // last non-Idle segment before a long one.
        std::size_t end = i, reach = i;
        while (end < segments.size() && (!idle(end) || brief(end))) {
            if (!idle(end)) reach = end + 1;
            ++end;
        }
        end = reach;
        bool bridged = false;
        for (std::size_t k = i; k < end && !bridged; ++k) bridged = idle(k);
        if (bridged) {
            const auto [best, d] = nearest(segments[i].first, segments[end - 1].last);
            if (rereads(i, end, best, d)) {
                out.push_back(merged(i, end, *best, d));
                i = end;
                continue;
            }
        }
        // Otherwise span by span, Idle segments kept.
        std::size_t k = i;
        while (k < end) {
            if (idle(k)) {
                out.push_back(segments[k++]);
                continue;
            }
            std::size_t stop = k;
            while (stop < end && !idle(stop)) ++stop;
            check_span(k, stop, out);
            k = stop;
        }
        i = end;
    }
    segments = std::move(out);
}

} // namespace smd::recognition
