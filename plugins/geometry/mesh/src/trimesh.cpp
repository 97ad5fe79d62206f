#include "trimesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace gmix {

Closest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Voronoi regions of the triangle, in the order of Ericson, Real-Time Collision Detection
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return {a, 1};
    const Vec3 bp = p - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return {b, 2};
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + d1 / (d1 - d3) * ab, 4};
    const Vec3 cp = p - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return {c, 3};
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + d2 / (d2 - d6) * ac, 6};
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return {b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b), 5};
    const Real den = 1 / (va + vb + vc);
    return {a + ab * (vb * den) + ac * (vc * den), 0};
}

Vec3 TriMesh::normal(std::size_t k) const {
    const Vec3 n = (v[t[k][1]] - v[t[k][0]]).cross(v[t[k][2]] - v[t[k][0]]);
    return n.normalized();
}

void TriMesh::build(Real feature_angle_deg, Real min_area) {
    const std::size_t nt = t.size();
    for (std::size_t k = 0; k < nt; ++k) {
        const Real area = 0.5 * (v[t[k][1]] - v[t[k][0]]).cross(v[t[k][2]] - v[t[k][0]]).norm();
        if (!(area > min_area))
            throw ConfigError(fmt::format(
                "triangle {} is degenerate (area {:.3g} m^2, vertices ({:.4g}, {:.4g}, {:.4g}), "
                "({:.4g}, {:.4g}, {:.4g}), ({:.4g}, {:.4g}, {:.4g})); remove it from the mesh",
                k, area, v[t[k][0]].x(), v[t[k][0]].y(), v[t[k][0]].z(), v[t[k][1]].x(),
                v[t[k][1]].y(), v[t[k][1]].z(), v[t[k][2]].x(), v[t[k][2]].y(), v[t[k][2]].z()));
    }
    // edges: (lo, hi) vertex pair -> (triangle, edge slot, direction lo->hi)
    struct Use {
        std::int32_t tri;
        int slot;
        bool forward;
    };
    std::map<std::pair<std::int32_t, std::int32_t>, std::vector<Use>> edges;
    for (std::size_t k = 0; k < nt; ++k)
        for (int e = 0; e < 3; ++e) {
            const std::int32_t a = t[k][e], b = t[k][(e + 1) % 3];
            edges[{std::min(a, b), std::max(a, b)}].push_back(
                {static_cast<std::int32_t>(k), e, a < b});
        }
    nb.assign(nt, {-1, -1, -1});
    open_edges = flipped_edges = 0;
    for (const auto& [key, uses] : edges) {
        if (uses.size() > 2)
            throw ConfigError(fmt::format(
                "the edge between vertices ({:.4g}, {:.4g}, {:.4g}) and ({:.4g}, {:.4g}, {:.4g}) "
                "belongs to {} triangles (a non-manifold mesh); split the mesh so that every edge "
                "has at most two triangles",
                v[key.first].x(), v[key.first].y(), v[key.first].z(), v[key.second].x(),
                v[key.second].y(), v[key.second].z(), uses.size()));
        if (uses.size() == 1) {
            ++open_edges;
            continue;
        }
        nb[uses[0].tri][uses[0].slot] = uses[1].tri;
        nb[uses[1].tri][uses[1].slot] = uses[0].tri;
        if (uses[0].forward == uses[1].forward) ++flipped_edges; // normals disagree
    }
    at_vertex.assign(v.size(), {});
    for (std::size_t k = 0; k < nt; ++k)
        for (int e = 0; e < 3; ++e) at_vertex[t[k][e]].push_back(static_cast<std::int32_t>(k));
    // patches: flood fill across edges whose normals differ by less than the feature angle
    // (the angle between unoriented normals, so a flipped triangle still joins its patch)
    const Real cos_feature = std::cos(feature_angle_deg * 3.14159265358979323846 / 180);
    patch_of.assign(nt, -1);
    patches.clear();
    for (std::size_t s = 0; s < nt; ++s) {
        if (patch_of[s] >= 0) continue;
        const auto id = static_cast<std::int32_t>(patches.size());
        patches.emplace_back();
        std::vector<std::int32_t> stack{static_cast<std::int32_t>(s)};
        patch_of[s] = id;
        while (!stack.empty()) {
            const std::int32_t k = stack.back();
            stack.pop_back();
            patches[id].push_back(k);
            for (int e = 0; e < 3; ++e) {
                const std::int32_t o = nb[k][e];
                if (o < 0 || patch_of[o] >= 0) continue;
                if (std::fabs(normal(k).dot(normal(o))) < cos_feature) continue;
                patch_of[o] = id;
                stack.push_back(o);
            }
        }
        std::sort(patches[id].begin(), patches[id].end());
    }
    patch_box.assign(patches.size(), Aabb{});
    for (std::size_t p = 0; p < patches.size(); ++p)
        for (std::int32_t k : patches[p])
            for (int e = 0; e < 3; ++e) patch_box[p].expand(v[t[k][e]]);
    build_trees();
}

namespace {
Real box_distance2(const Aabb& b, const Vec3& x) {
    const Vec3 d = (b.lo - x).cwiseMax(x - b.hi).cwiseMax(Vec3::Zero());
    return d.squaredNorm();
}
} // namespace

void TriMesh::build_trees() {
    trees.assign(patches.size(), {});
    tree_tris.assign(patches.size(), {});
    for (std::size_t p = 0; p < patches.size(); ++p) {
        std::vector<std::int32_t>& tris = tree_tris[p];
        tris = patches[p];
        std::vector<Node>& nodes = trees[p];
        auto centre = [&](std::int32_t k) { return (v[t[k][0]] + v[t[k][1]] + v[t[k][2]]) / 3; };
        // iterative median split on the longest axis of the centres
        struct Job {
            std::int32_t node, first, count;
        };
        nodes.push_back({});
        std::vector<Job> jobs{{0, 0, static_cast<std::int32_t>(tris.size())}};
        while (!jobs.empty()) {
            const Job j = jobs.back();
            jobs.pop_back();
            Aabb box, cbox;
            for (std::int32_t q = j.first; q < j.first + j.count; ++q) {
                for (int c = 0; c < 3; ++c) box.expand(v[t[tris[q]][c]]);
                cbox.expand(centre(tris[q]));
            }
            nodes[j.node].box = box;
            if (j.count <= 8) {
                nodes[j.node].first = j.first;
                nodes[j.node].count = j.count;
                continue;
            }
            const Vec3 ext = cbox.hi - cbox.lo;
            int axis = 0;
            if (ext[1] > ext[axis]) axis = 1;
            if (ext[2] > ext[axis]) axis = 2;
            const std::int32_t half = j.count / 2;
            std::nth_element(tris.begin() + j.first, tris.begin() + j.first + half,
                             tris.begin() + j.first + j.count, [&](std::int32_t a, std::int32_t b) {
                                 const Real ca = centre(a)[axis], cb = centre(b)[axis];
                                 return ca < cb || (ca == cb && a < b);
                             });
            const auto l = static_cast<std::int32_t>(nodes.size());
            nodes.push_back({});
            nodes.push_back({});
            nodes[j.node].left = l;
            nodes[j.node].right = l + 1;
            jobs.push_back({l, j.first, half});
            jobs.push_back({l + 1, j.first + half, j.count - half});
        }
    }
}

TriMesh::Nearest TriMesh::nearest(std::size_t e, const Vec3& x) const {
    Nearest best;
    const std::vector<Node>& nodes = trees[e];
    const std::vector<std::int32_t>& tris = tree_tris[e];
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes[static_cast<std::size_t>(stack[--top])];
        if (box_distance2(n.box, x) > best.d2) continue; // ties may still hold a lower index
        if (n.left < 0) {
            for (std::int32_t q = n.first; q < n.first + n.count; ++q) {
                const std::int32_t k = tris[static_cast<std::size_t>(q)];
                const auto& w = t[static_cast<std::size_t>(k)];
                const Closest c = closest_on_triangle(x, v[w[0]], v[w[1]], v[w[2]]);
                const Real d2 = (x - c.q).squaredNorm();
                if (d2 < best.d2 || (d2 == best.d2 && k < best.tri)) best = {k, c, d2};
            }
            continue;
        }
        // nearer child last, so it is searched first
        const Real dl = box_distance2(nodes[static_cast<std::size_t>(n.left)].box, x),
                   dr = box_distance2(nodes[static_cast<std::size_t>(n.right)].box, x);
        if (top + 2 > 64) throw RuntimeError("mesh: box tree deeper than 64 levels");
        if (dl < dr) {
            stack[top++] = n.right;
            stack[top++] = n.left;
        } else {
            stack[top++] = n.left;
            stack[top++] = n.right;
        }
    }
    return best;
}

namespace {
struct Welder {
    TriMesh& m;
    std::map<std::array<double, 3>, std::int32_t> index;
    std::int32_t add(const std::array<double, 3>& x) {
        auto [it, fresh] = index.emplace(x, static_cast<std::int32_t>(m.v.size()));
        if (fresh) m.v.emplace_back(x[0], x[1], x[2]);
        return it->second;
    }
};
} // namespace

TriMesh read_stl(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(fmt::format("cannot open STL file '{}'", path));
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    TriMesh m;
    Welder w{m, {}};
    // binary: 80-byte header, uint32 count, 50 bytes per triangle
    if (data.size() >= 84) {
        std::uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);
        if (data.size() == 84 + 50 * static_cast<std::size_t>(n)) {
            for (std::uint32_t k = 0; k < n; ++k) {
                const char* r = data.data() + 84 + 50 * static_cast<std::size_t>(k) + 12;
                std::array<std::int32_t, 3> tri{};
                for (int c = 0; c < 3; ++c) {
                    float f[3];
                    std::memcpy(f, r + 12 * c, 12);
                    if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2]))
                        throw ConfigError(fmt::format(
                            "STL file '{}': triangle {} has a non-finite vertex", path, k));
                    tri[c] = w.add({f[0], f[1], f[2]});
                }
                m.t.push_back(tri);
            }
            if (m.t.empty()) throw ConfigError(fmt::format("STL file '{}' has no triangles", path));
            return m;
        }
    }
    std::istringstream ss(data);
    std::string line, word;
    std::size_t lineno = 0;
    std::vector<std::int32_t> corners;
    bool solid = false;
    while (std::getline(ss, line)) {
        ++lineno;
        std::istringstream ls(line);
        if (!(ls >> word)) continue;
        if (!solid) {
            if (word != "solid")
                throw ConfigError(fmt::format("STL file '{}': neither a binary STL (size {} bytes "
                                              "does not match its triangle count) nor an ASCII "
                                              "one (line 1 does not start with 'solid')",
                                              path, data.size()));
            solid = true;
            continue;
        }
        if (word == "vertex") {
            std::array<double, 3> x{};
            if (!(ls >> x[0] >> x[1] >> x[2]) || !std::isfinite(x[0]) || !std::isfinite(x[1]) ||
                !std::isfinite(x[2]))
                throw ConfigError(
                    fmt::format("{}:{}: expected 'vertex x y z' with three numbers", path, lineno));
            corners.push_back(w.add(x));
        } else if (word == "endfacet") {
            if (corners.size() != 3)
                throw ConfigError(fmt::format("{}:{}: a facet needs exactly three vertices, this "
                                              "one has {}",
                                              path, lineno, corners.size()));
            m.t.push_back({corners[0], corners[1], corners[2]});
            corners.clear();
        }
    }
    if (m.t.empty()) throw ConfigError(fmt::format("STL file '{}' has no triangles", path));
    return m;
}

} // namespace gmix
