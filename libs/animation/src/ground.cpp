// intersect, Ground, height_field and read_ground (ground.hpp): the ground of trajectory transfer
// (thesis §5.2, "Projecting the curve segment"), onto which every point of an action curve is cast
// along gravity with the ray–triangle test of Möller & Trumbore (1997, "Fast, minimum storage
// ray-triangle intersection"), keeping the closest hit. The thesis tests all triangles; a bounding
// volume hierarchy (binned surface-area heuristic, Wald 2007 "On fast construction of SAH-based
// bounding volume hierarchies") gives the same closest hit in logarithmic time. read_ground loads a
// glTF file through the character reader's loader (gltf::load_file, gltf_load.cpp) and collects its
// scene's triangles in world space.
//
// Decisions:
//  - Barycentrics are accepted within 1e-9 outside [0, 1] (and u + v ≤ 1 + 1e-9): a ray through a
//    shared edge or vertex, which rounding may put a hair outside every triangle meeting there, hits
//    one of them. Node boxes are padded by more than that slack, so the BVH never culls a triangle
//    the plain test accepts: BVH and brute force give the same hit, ties (equal t) going to the
//    lower triangle index in both.
//  - "Parallel" is relative: |det| ≤ 1e-12·|direction|·|e1 × e2| (the sine of the angle between the
//    ray and the plane below 1e-12), so the test does not depend on units. Triangles whose sine of
//    the angle between their edges is below 1e-12 are degenerate: kept in triangles() for indices,
//    left out of the BVH.
//  - Queries do not throw (they run per sample); non-finite input gives nullopt. Building throws.
//  - Build is iterative; past depth 48 nodes are split at the object median, so the tree is at most
//    48 + 32 levels deep and traversal uses a fixed stack.
//  - glTF: skinned meshes are read in their bind pose and the skinned node's own transform is
//    ignored, as glTF 2.0 specifies (joint world × inverse bind matrix is the identity at rest in
//    the common case); morph targets are ignored. Both with a warning.
#include <smd/animation/ground.hpp>

#include "gltf_load.hpp"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace smd::animation {

namespace {

constexpr double barycentric_slack = 1e-9;
constexpr double parallel_sine = 1e-12;
constexpr double degenerate_sine = 1e-12;
constexpr std::size_t max_depth = 48 + 32 + 2; // see the build; the traversal stack holds one branch per level
constexpr std::size_t max_leaf = 4;            // a node of at most this many triangles is a leaf
constexpr std::size_t max_sah_leaf = 16;       // one of more is always split
constexpr std::size_t bins = 16;

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The Möller–Trumbore core on precomputed edges; t is written on a hit (any sign).
inline bool moller_trumbore(const glm::dvec3& origin, const glm::dvec3& direction, double direction_length,
                            const glm::dvec3& a, const glm::dvec3& e1, const glm::dvec3& e2, double det_floor,
                            double& t) {
    const glm::dvec3 pvec = glm::cross(direction, e2);
    const double det = glm::dot(e1, pvec);
    if (!(std::abs(det) > det_floor * direction_length)) return false;
    const double inv_det = 1.0 / det;
    const glm::dvec3 tvec = origin - a;
    const double u = glm::dot(tvec, pvec) * inv_det;
    if (u < -barycentric_slack || u > 1.0 + barycentric_slack) return false;
    const glm::dvec3 qvec = glm::cross(tvec, e1);
    const double v = glm::dot(direction, qvec) * inv_det;
    if (v < -barycentric_slack || u + v > 1.0 + barycentric_slack) return false;
    t = glm::dot(e2, qvec) * inv_det;
    return true;
}

// det_floor for a triangle, or a negative value when it is degenerate.
double det_floor_of(const glm::dvec3& e1, const glm::dvec3& e2) {
    const double n = glm::length(glm::cross(e1, e2));
    const double l1 = glm::length(e1);
    const double l2 = glm::length(e2);
    if (!(n > degenerate_sine * l1 * l2) || !(n > 0.0)) return -1.0;
    return parallel_sine * n;
}

glm::dvec3 facing_normal(const glm::dvec3& e1, const glm::dvec3& e2, const glm::dvec3& direction) {
    glm::dvec3 n = glm::normalize(glm::cross(e1, e2));
    if (glm::dot(n, direction) > 0.0) n = -n;
    return n;
}

bool valid_ray(const glm::dvec3& origin, const glm::dvec3& direction) {
    return finite(origin) && finite(direction) && (direction.x != 0.0 || direction.y != 0.0 || direction.z != 0.0);
}

} // namespace

std::optional<RayHit> intersect(const glm::dvec3& origin, const glm::dvec3& direction, const Triangle& triangle) {
    if (!valid_ray(origin, direction) || !finite(triangle.a) || !finite(triangle.b) || !finite(triangle.c))
        return std::nullopt;
    const glm::dvec3 e1 = triangle.b - triangle.a;
    const glm::dvec3 e2 = triangle.c - triangle.a;
    const double det_floor = det_floor_of(e1, e2);
    if (det_floor < 0.0) return std::nullopt;
    double t = 0.0;
    if (!moller_trumbore(origin, direction, glm::length(direction), triangle.a, e1, e2, det_floor, t) || !(t >= 0.0))
        return std::nullopt;
    return RayHit{t, origin + t * direction, facing_normal(e1, e2, direction), 0};
}

// --- BVH ------------------------------------------------------------------------------------------

struct GroundBuilder {
    struct Item { // a non-degenerate triangle during the build
        glm::dvec3 min;
        glm::dvec3 max;
        glm::dvec3 centroid;
        std::uint32_t triangle;
    };
    struct Box {
        glm::dvec3 min{std::numeric_limits<double>::infinity()};
        glm::dvec3 max{-std::numeric_limits<double>::infinity()};
        void grow(const glm::dvec3& lo, const glm::dvec3& hi) {
            min = glm::min(min, lo);
            max = glm::max(max, hi);
        }
        double area() const {
            const glm::dvec3 d = max - min;
            if (!(d.x >= 0.0)) return 0.0;
            return 2.0 * (d.x * d.y + d.y * d.z + d.z * d.x);
        }
    };

    static void build(Ground& g) {
        const std::vector<Triangle>& tris = g.m_triangles;
        std::vector<Item> items;
        items.reserve(tris.size());
        for (std::size_t i = 0; i < tris.size(); ++i) {
            const Triangle& t = tris[i];
            if (det_floor_of(t.b - t.a, t.c - t.a) < 0.0) continue;
            const glm::dvec3 lo = glm::min(t.a, glm::min(t.b, t.c));
            const glm::dvec3 hi = glm::max(t.a, glm::max(t.b, t.c));
            // More than the barycentric slack can reach outside the triangle, plus rounding.
            const glm::dvec3 extent = hi - lo;
            const glm::dvec3 magnitude = glm::max(glm::abs(lo), glm::abs(hi));
            const double pad = 1e-7 * std::max({extent.x, extent.y, extent.z}) +
                               1e-14 * std::max({magnitude.x, magnitude.y, magnitude.z}) + 1e-300;
            items.push_back({lo - pad, hi + pad, (lo + hi) * 0.5, std::uint32_t(i)});
        }
        if (items.empty()) return;
        g.m_nodes.reserve(2 * items.size() / max_leaf + 1);
        g.m_leaf.reserve(items.size());

        struct Task {
            std::size_t begin, end, depth;
            std::size_t parent; // the inner node whose second child this is, or npos
        };
        constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
        std::vector<Task> stack{{0, items.size(), 0, npos}};
        while (!stack.empty()) {
            const Task task = stack.back();
            stack.pop_back();
            const std::size_t index = g.m_nodes.size();
            if (task.parent != npos) g.m_nodes[task.parent].index = std::uint32_t(index);
            Box box, centroids;
            for (std::size_t i = task.begin; i < task.end; ++i) {
                box.grow(items[i].min, items[i].max);
                centroids.grow(items[i].centroid, items[i].centroid);
            }
            Ground::Node node;
            node.min = box.min;
            node.max = box.max;
            const std::size_t n = task.end - task.begin;
            const std::size_t mid = n <= max_leaf ? task.begin : split(items, task, box, centroids);
            if (mid == task.begin) { // a leaf
                node.index = std::uint32_t(g.m_leaf.size());
                node.count = std::uint32_t(n);
                for (std::size_t i = task.begin; i < task.end; ++i) {
                    const Triangle& t = tris[items[i].triangle];
                    const glm::dvec3 e1 = t.b - t.a;
                    const glm::dvec3 e2 = t.c - t.a;
                    g.m_leaf.push_back({t.a, e1, e2, det_floor_of(e1, e2), items[i].triangle});
                }
                g.m_nodes.push_back(node);
                continue;
            }
            g.m_nodes.push_back(node);
            stack.push_back({mid, task.end, task.depth + 1, index});
            stack.push_back({task.begin, mid, task.depth + 1, npos}); // next, so it is node index + 1
        }
    }

    static std::size_t bin_of(double centroid, double lo, double scale) {
        return std::min(bins - 1, std::size_t((centroid - lo) * scale));
    }

    // Partitions [begin, end) and returns the first item of the second half, or begin for a leaf.
    template <class TaskT>
    static std::size_t split(std::vector<Item>& items, const TaskT& task, const Box& box, const Box& centroids) {
        const std::size_t n = task.end - task.begin;
        const glm::dvec3 extent = centroids.max - centroids.min;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        const auto begin = items.begin() + std::ptrdiff_t(task.begin);
        const auto end = items.begin() + std::ptrdiff_t(task.end);
        const auto median = [&] {
            const auto m = begin + std::ptrdiff_t(n / 2);
            std::nth_element(begin, m, end,
                             [axis](const Item& l, const Item& r) { return l.centroid[axis] < r.centroid[axis]; });
            return task.begin + n / 2;
        };
        if (!(extent[axis] > 0.0)) return n > max_sah_leaf ? median() : task.begin; // all centroids equal
        if (task.depth >= 48) return median();

        // Binned SAH along every axis with extent.
        double best_cost = std::numeric_limits<double>::infinity();
        int best_axis = -1;
        std::size_t best_bin = 0;
        for (int a = 0; a < 3; ++a) {
            if (!(extent[a] > 0.0)) continue;
            std::array<Box, bins> bin_box;
            std::array<std::size_t, bins> bin_count{};
            const double scale = double(bins) / extent[a];
            for (auto it = begin; it != end; ++it) {
                const std::size_t b = bin_of(it->centroid[a], centroids.min[a], scale);
                bin_box[b].grow(it->min, it->max);
                ++bin_count[b];
            }
            std::array<double, bins> right_area{};
            std::array<std::size_t, bins> right_count{};
            Box acc;
            std::size_t count = 0;
            for (std::size_t b = bins - 1; b > 0; --b) {
                acc.grow(bin_box[b].min, bin_box[b].max);
                count += bin_count[b];
                right_area[b] = acc.area();
                right_count[b] = count;
            }
            acc = Box{};
            count = 0;
            for (std::size_t b = 0; b + 1 < bins; ++b) {
                acc.grow(bin_box[b].min, bin_box[b].max);
                count += bin_count[b];
                if (count == 0 || right_count[b + 1] == 0) continue;
                const double cost = acc.area() * double(count) + right_area[b + 1] * double(right_count[b + 1]);
                if (cost < best_cost) {
                    best_cost = cost;
                    best_axis = a;
                    best_bin = b;
                }
            }
        }
        // Leaf when splitting does not pay (traversal cost 1, intersection cost 1 per triangle).
        const double area = box.area();
        const double split_cost = area > 0.0 ? 1.0 + best_cost / area : std::numeric_limits<double>::infinity();
        if (best_axis < 0) return median();
        if (split_cost >= double(n) && n <= max_sah_leaf) return task.begin;
        const double scale = double(bins) / extent[best_axis];
        const double lo = centroids.min[best_axis];
        const auto middle = std::partition(
            begin, end, [&](const Item& it) { return bin_of(it.centroid[best_axis], lo, scale) <= best_bin; });
        const std::size_t mid = task.begin + std::size_t(middle - begin);
        if (mid == task.begin || mid == task.end) return median();
        return mid;
    }

    // Entry t of the ray into a node's box within [0, t_max], or a negative value on a miss.
    struct RayData {
        glm::dvec3 origin;
        glm::dvec3 direction;
        glm::dvec3 inverse; // 1 / direction; unused on axes where the direction is 0
        std::array<bool, 3> flat;
        double length;
    };

    static double enter(const Ground::Node& node, const RayData& ray, double t_max) {
        double t0 = 0.0;
        double t1 = t_max;
        for (int a = 0; a < 3; ++a) {
            if (ray.flat[std::size_t(a)]) {
                if (ray.origin[a] < node.min[a] || ray.origin[a] > node.max[a]) return -1.0;
                continue;
            }
            double near = (node.min[a] - ray.origin[a]) * ray.inverse[a];
            double far = (node.max[a] - ray.origin[a]) * ray.inverse[a];
            if (near > far) std::swap(near, far);
            t0 = std::max(t0, near);
            t1 = std::min(t1, far);
            if (t0 > t1) return -1.0;
        }
        return t0;
    }

    static std::optional<RayHit> raycast(const Ground& g, const glm::dvec3& origin, const glm::dvec3& direction,
                                         double t_max) {
        if (g.m_nodes.empty()) return std::nullopt;
        RayData ray{origin, direction, {}, {}, glm::length(direction)};
        for (int a = 0; a < 3; ++a) {
            ray.flat[std::size_t(a)] = direction[a] == 0.0;
            ray.inverse[a] = ray.flat[std::size_t(a)] ? 0.0 : 1.0 / direction[a];
        }
        double best_t = t_max;
        std::size_t best = Ground::no_triangle;
        const Ground::LeafTriangle* best_leaf = nullptr;
        std::array<std::uint32_t, max_depth + 2> stack{};
        std::size_t top = 0;
        if (enter(g.m_nodes[0], ray, best_t) < 0.0) return std::nullopt;
        std::uint32_t current = 0;
        for (;;) {
            const Ground::Node& node = g.m_nodes[current];
            if (node.count > 0) {
                for (std::uint32_t i = node.index; i < node.index + node.count; ++i) {
                    const Ground::LeafTriangle& lt = g.m_leaf[i];
                    double t = 0.0;
                    if (!moller_trumbore(origin, direction, ray.length, lt.a, lt.e1, lt.e2, lt.det_floor, t)) continue;
                    if (!(t >= 0.0) || t > best_t) continue;
                    if (t == best_t && best_leaf != nullptr && lt.triangle > best) continue;
                    best_t = t;
                    best = lt.triangle;
                    best_leaf = &lt;
                }
            } else {
                const std::uint32_t first = current + 1;
                const std::uint32_t second = node.index;
                const double t_first = enter(g.m_nodes[first], ray, best_t);
                const double t_second = enter(g.m_nodes[second], ray, best_t);
                if (t_first >= 0.0 && t_second >= 0.0) {
                    const bool first_near = t_first <= t_second;
                    stack[top++] = first_near ? second : first;
                    current = first_near ? first : second;
                    continue;
                }
                if (t_first >= 0.0) {
                    current = first;
                    continue;
                }
                if (t_second >= 0.0) {
                    current = second;
                    continue;
                }
            }
            // Pop, skipping nodes now farther than the best hit.
            bool next = false;
            while (top > 0) {
                current = stack[--top];
                if (enter(g.m_nodes[current], ray, best_t) >= 0.0) {
                    next = true;
                    break;
                }
            }
            if (!next) break;
        }
        if (best_leaf == nullptr) return std::nullopt;
        return RayHit{best_t, origin + best_t * direction, facing_normal(best_leaf->e1, best_leaf->e2, direction),
                      best};
    }
};

// --- Ground ---------------------------------------------------------------------------------------

Ground::Ground() {
    m_bounds.min = {-inf, 0.0, -inf};
    m_bounds.max = {inf, 0.0, inf};
}

Ground Ground::plane(double height) {
    if (!std::isfinite(height)) throw Error("ground plane height is not finite");
    Ground g;
    g.m_plane_height = height;
    g.m_bounds.min.y = height;
    g.m_bounds.max.y = height;
    return g;
}

Ground Ground::mesh(std::vector<Triangle> triangles, std::string source) {
    if (triangles.size() >= std::size_t(std::numeric_limits<std::uint32_t>::max()))
        throw Error(Location{source, {}, {}, {}},
                    "too many triangles for a ground (" + std::to_string(triangles.size()) + ")");
    Ground g;
    g.m_is_plane = false;
    g.m_source = std::move(source);
    g.m_bounds.min = glm::dvec3(inf);
    g.m_bounds.max = glm::dvec3(-inf);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const Triangle& t = triangles[i];
        if (!finite(t.a) || !finite(t.b) || !finite(t.c))
            throw Error(Location{g.m_source, {}, {}, "triangle " + std::to_string(i)}, "a vertex is not finite");
        g.m_bounds.min = glm::min(g.m_bounds.min, glm::min(t.a, glm::min(t.b, t.c)));
        g.m_bounds.max = glm::max(g.m_bounds.max, glm::max(t.a, glm::max(t.b, t.c)));
    }
    g.m_triangles = std::move(triangles);
    GroundBuilder::build(g);
    return g;
}

std::optional<RayHit> Ground::raycast(const glm::dvec3& origin, const glm::dvec3& direction, double t_max) const {
    if (!valid_ray(origin, direction) || !(t_max >= 0.0)) return std::nullopt;
    if (m_is_plane) {
        if (direction.y == 0.0) return std::nullopt;
        const double t = (m_plane_height - origin.y) / direction.y;
        if (!(t >= 0.0) || t > t_max) return std::nullopt;
        glm::dvec3 point = origin + t * direction;
        point.y = m_plane_height;
        return RayHit{t, point, {0.0, direction.y < 0.0 ? 1.0 : -1.0, 0.0}, no_triangle};
    }
    return GroundBuilder::raycast(*this, origin, direction, t_max);
}

std::optional<RayHit> Ground::project_hit(const glm::dvec3& p) const {
    if (!finite(p)) return std::nullopt;
    if (m_is_plane) {
        const bool down = p.y >= m_plane_height;
        return RayHit{
            std::abs(p.y - m_plane_height), {p.x, m_plane_height, p.z}, {0.0, down ? 1.0 : -1.0, 0.0}, no_triangle};
    }
    if (auto hit = raycast(p, {0.0, -1.0, 0.0})) return hit;
    return raycast(p, {0.0, 1.0, 0.0});
}

std::optional<glm::dvec3> Ground::project(const glm::dvec3& p) const {
    const std::optional<RayHit> hit = project_hit(p);
    if (!hit) return std::nullopt;
    // The vertical ray keeps x and z exactly; only the height comes from the triangle.
    return glm::dvec3(p.x, hit->point.y, p.z);
}

Ground height_field(std::size_t n, double x0, double x1, double z0, double z1,
                    const std::function<double(double x, double z)>& height) {
    const std::string source = "height field";
    if (n == 0) throw Error(Location{source, {}, {}, {}}, "needs at least one cell");
    if (n > 30000) throw Error(Location{source, {}, {}, {}}, "too many cells (" + std::to_string(n) + " per side)");
    if (!std::isfinite(x0) || !std::isfinite(x1) || !std::isfinite(z0) || !std::isfinite(z1) || !(x1 > x0) ||
        !(z1 > z0))
        throw Error(Location{source, {}, {}, {}}, "the extent must be finite and non-empty");
    if (!height) throw Error(Location{source, {}, {}, {}}, "no height function");
    const std::size_t m = n + 1;
    std::vector<glm::dvec3> v(m * m);
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j) {
            // Exact ends, so adjacent fields built over touching extents share their border.
            const double x = i == n ? x1 : x0 + (x1 - x0) * double(i) / double(n);
            const double z = j == n ? z1 : z0 + (z1 - z0) * double(j) / double(n);
            const double y = height(x, z);
            if (!std::isfinite(y))
                throw Error(Location{source, {}, {}, "vertex (" + std::to_string(i) + ", " + std::to_string(j) + ")"},
                            "height is not finite");
            v[i * m + j] = {x, y, z};
        }
    std::vector<Triangle> triangles;
    triangles.reserve(2 * n * n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            const glm::dvec3& p00 = v[i * m + j];
            const glm::dvec3& p01 = v[i * m + j + 1];
            const glm::dvec3& p10 = v[(i + 1) * m + j];
            const glm::dvec3& p11 = v[(i + 1) * m + j + 1];
            triangles.push_back({p00, p01, p10});
            triangles.push_back({p01, p11, p10});
        }
    return Ground::mesh(std::move(triangles), source);
}

// --- glTF -----------------------------------------------------------------------------------------

namespace {

using gltf::fail;
using gltf::node_label;

std::string mesh_label(const tinygltf::Model& model, std::size_t m) {
    const std::string& name = model.meshes[m].name;
    return "mesh " + std::to_string(m) + (name.empty() ? "" : " ('" + name + "')");
}

// A node's local matrix: its own, or translation × rotation × scale of the parts it gives.
glm::dmat4 local_matrix(const tinygltf::Node& node, const std::string& file, const std::string& where) {
    const gltf::NodeTransform local = gltf::node_transform(node, file, where);
    if (local.matrix) return *local.matrix;
    glm::dmat4 m(1.0);
    if (local.translation) m = glm::translate(m, *local.translation);
    if (local.rotation) m = m * glm::mat4_cast(*local.rotation);
    if (local.scale) m = glm::scale(m, *local.scale);
    return m;
}

struct GroundReader {
    const std::string& file;
    const tinygltf::Model& model;
    std::vector<std::string>& warnings;
    // Per mesh, its triangles in mesh space, read once however often the mesh is instanced.
    std::vector<std::optional<std::vector<Triangle>>> local;
    std::size_t skinned = 0; // instances, warned about once
    std::string first_skinned;
    std::size_t morphed = 0; // primitives with morph targets

    void warn(const std::string& where, const std::string& message) {
        warnings.push_back(format_location(Location{file, {}, {}, where}) + ": " + message);
    }

    const std::vector<Triangle>& mesh_triangles(std::size_t m) {
        if (local[m]) return *local[m];
        std::vector<Triangle> out;
        const tinygltf::Mesh& mesh = model.meshes[m];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
            read_primitive(mesh_label(model, m) + ", primitive " + std::to_string(p), mesh.primitives[p], out);
        local[m] = std::move(out);
        return *local[m];
    }

    void read_primitive(const std::string& where, const tinygltf::Primitive& prim, std::vector<Triangle>& out) {
        static const char* const mode_names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            warn(where, "skipped: mode " +
                            (mode >= 0 && mode < 4 ? std::string(mode_names[mode]) : std::to_string(mode)) +
                            " has no triangles");
            return;
        }
        const auto position = prim.attributes.find("POSITION");
        if (position == prim.attributes.end()) {
            warn(where, "skipped: no POSITION attribute");
            return;
        }
        if (!prim.targets.empty()) ++morphed;
        const gltf::AccessorData pos = gltf::read_accessor(model, position->second, file, where + ", POSITION");
        if (pos.components != 3)
            fail(file, where + ", POSITION (accessor " + std::to_string(position->second) + ")", "is not VEC3");
        std::vector<glm::dvec3> vertices(pos.count);
        for (std::size_t i = 0; i < pos.count; ++i) {
            vertices[i] = {pos.values[3 * i], pos.values[3 * i + 1], pos.values[3 * i + 2]};
            if (!finite(vertices[i]))
                fail(file, where + ", POSITION (accessor " + std::to_string(position->second) + ")",
                     "vertex " + std::to_string(i) + " is not finite");
        }
        std::vector<std::size_t> index;
        if (prim.indices >= 0) {
            const std::string what = where + ", indices (accessor " + std::to_string(prim.indices) + ")";
            if (std::size_t(prim.indices) >= model.accessors.size()) fail(file, what, "does not exist");
            const int type = model.accessors[std::size_t(prim.indices)].componentType;
            if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
                fail(file, what, "indices must be unsigned integers");
            const gltf::AccessorData idx = gltf::read_accessor(model, prim.indices, file, where + ", indices");
            if (idx.components != 1) fail(file, what, "is not SCALAR");
            index.resize(idx.count);
            for (std::size_t i = 0; i < idx.count; ++i) {
                const double v = idx.values[i];
                if (!(v < double(vertices.size())))
                    fail(file, what,
                         "index " + std::to_string(std::uint64_t(v)) + " at " + std::to_string(i) +
                             " is not below the vertex count " + std::to_string(vertices.size()));
                index[i] = std::size_t(v);
            }
        } else {
            index.resize(vertices.size());
            for (std::size_t i = 0; i < index.size(); ++i)
                index[i] = i;
        }
        const auto vertex = [&](std::size_t i) { return vertices[index[i]]; };
        const std::size_t n = index.size();
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (n % 3 != 0)
                warn(where, std::to_string(n) + " vertices is not a multiple of 3: the last " + std::to_string(n % 3) +
                                " ignored");
            for (std::size_t i = 0; i + 2 < n; i += 3)
                out.push_back({vertex(i), vertex(i + 1), vertex(i + 2)});
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) { // glTF 2.0 §3.7.2.1: {v_i, v_i+(1+i%2), v_i+(2−i%2)}
            for (std::size_t i = 0; i + 2 < n; ++i)
                out.push_back({vertex(i), vertex(i + 1 + i % 2), vertex(i + 2 - i % 2)});
        } else { // fan: {v_i+1, v_i+2, v_0}
            for (std::size_t i = 0; i + 2 < n; ++i)
                out.push_back({vertex(i + 1), vertex(i + 2), vertex(0)});
        }
        if (n < 3) warn(where, "fewer than 3 vertices: no triangle");
    }

    std::vector<Triangle> collect() {
        gltf::check_buffer_views(model, file, false);
        local.assign(model.meshes.size(), std::nullopt);
        std::vector<int> roots;
        int scene = model.defaultScene;
        if (scene >= 0 && std::size_t(scene) >= model.scenes.size())
            fail(file, "scene", "default scene " + std::to_string(scene) + " does not exist");
        if (scene < 0 && !model.scenes.empty()) scene = 0;
        if (scene >= 0) {
            roots = model.scenes[std::size_t(scene)].nodes;
        } else {
            std::vector<char> is_child(model.nodes.size(), 0);
            for (const tinygltf::Node& node : model.nodes)
                for (int c : node.children)
                    if (c >= 0 && std::size_t(c) < model.nodes.size()) is_child[std::size_t(c)] = 1;
            for (std::size_t i = 0; i < model.nodes.size(); ++i)
                if (!is_child[i]) roots.push_back(int(i));
        }
        std::vector<Triangle> out;
        std::vector<char> visited(model.nodes.size(), 0);
        std::vector<std::pair<int, glm::dmat4>> stack;
        for (auto it = roots.rbegin(); it != roots.rend(); ++it)
            stack.emplace_back(*it, glm::dmat4(1.0));
        while (!stack.empty()) {
            const auto [n, parent] = stack.back();
            stack.pop_back();
            if (n < 0 || std::size_t(n) >= model.nodes.size())
                fail(file, "scene", "node " + std::to_string(n) + " does not exist");
            const std::size_t ni = std::size_t(n);
            if (visited[ni]) fail(file, node_label(model, ni), "is reached twice (two parents or a cycle)");
            visited[ni] = 1;
            const tinygltf::Node& node = model.nodes[ni];
            const glm::dmat4 world = parent * local_matrix(node, file, node_label(model, ni));
            for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
                stack.emplace_back(*c, world);
            if (node.mesh < 0) continue;
            if (std::size_t(node.mesh) >= model.meshes.size())
                fail(file, node_label(model, ni), "mesh " + std::to_string(node.mesh) + " does not exist");
            glm::dmat4 placement = world;
            if (node.skin >= 0) {
                if (skinned++ == 0) first_skinned = node_label(model, ni);
                placement = glm::dmat4(1.0);
            }
            for (const Triangle& t : mesh_triangles(std::size_t(node.mesh))) {
                const auto place = [&](const glm::dvec3& v) { return glm::dvec3(placement * glm::dvec4(v, 1.0)); };
                out.push_back({place(t.a), place(t.b), place(t.c)});
            }
        }
        if (skinned > 0)
            warn(first_skinned + (skinned > 1 ? " and " + std::to_string(skinned - 1) + " more" : std::string()),
                 "skinned: read in the bind pose (a skinned node's own transform is ignored)");
        if (morphed > 0) warn("", "morph targets of " + std::to_string(morphed) + " primitive(s) ignored");
        return out;
    }
};

} // namespace

GroundFile read_ground(const std::string& path) {
    gltf::LoadOptions options;
    options.keep_images = false;
    gltf::Loaded loaded = gltf::load_file(path, options);
    const tinygltf::Model& model = loaded.model;
    GroundFile result;
    result.warnings = std::move(loaded.warnings);
    GroundReader reader{path, model, result.warnings, {}, 0, {}, 0};
    std::vector<Triangle> triangles = reader.collect();
    if (triangles.empty())
        fail(path, "", "no triangles in the scene (" + std::to_string(model.meshes.size()) + " meshes)");
    result.ground = Ground::mesh(std::move(triangles), path);
    return result;
}

} // namespace smd::animation
