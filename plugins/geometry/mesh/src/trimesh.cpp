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

Vec3 TriMesh::patch_normal(std::size_t k) const {
    return flip[k] ? Vec3(-normal(k)) : normal(k);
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
    // and one orientation per patch: a triangle whose winding disagrees with the neighbour it is
    // reached from is flipped (the patch's lowest triangle, where the fill starts, keeps its own)
    const Real cos_feature = std::cos(feature_angle_deg * 3.14159265358979323846 / 180);
    patch_of.assign(nt, -1);
    flip.assign(nt, 0);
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
                // k runs the shared edge a -> b; o agrees when it runs b -> a
                const std::int32_t a = t[k][e], b = t[k][(e + 1) % 3];
                bool same_way = false;
                for (int f = 0; f < 3; ++f)
                    if (t[o][f] == a && t[o][(f + 1) % 3] == b) same_way = true;
                flip[o] = static_cast<char>(flip[k] ^ (same_way ? 1 : 0));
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

namespace {
using Poly = std::array<Vec3, 12>; // a triangle clipped by up to six planes has at most 9 corners

/// Keeps the part of the polygon p[0, n) with x[axis] <= s (keep_low) or >= s.
int clip(const Poly& p, int n, int axis, Real s, bool keep_low, Poly& out) {
    int m = 0;
    for (int k = 0; k < n; ++k) {
        const Vec3& a = p[static_cast<std::size_t>(k)];
        const Vec3& b = p[static_cast<std::size_t>((k + 1) % n)];
        const Real da = keep_low ? s - a[axis] : a[axis] - s;
        const Real db = keep_low ? s - b[axis] : b[axis] - s;
        if (da >= 0) out[static_cast<std::size_t>(m++)] = a;
        if ((da >= 0) != (db >= 0)) {
            Vec3 q = a + (da / (da - db)) * (b - a);
            q[axis] = s;
            out[static_cast<std::size_t>(m++)] = q;
        }
    }
    return m;
}

void grow(Aabb& into, const Aabb& b) {
    into.expand(b.lo);
    into.expand(b.hi);
}

Real half_area(const Aabb& b) {
    const Vec3 e = (b.hi - b.lo).cwiseMax(Vec3::Zero());
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
}

struct Ref {
    std::int32_t tri;
    Aabb box;
};

/// A piece of a triangle that straddles the plane x[sa] = s: the triangle's part inside the
/// piece's box, then either side of s, each with the box of its own clipped polygon (padded).
void cut_piece(const std::vector<Vec3>& v, const std::vector<std::array<std::int32_t, 3>>& t,
               const Ref& q, int sa, Real s, Real pad, std::vector<Ref>& left,
               std::vector<Ref>& right) {
    Poly a{}, b{};
    for (int c = 0; c < 3; ++c) a[static_cast<std::size_t>(c)] = v[t[q.tri][c]];
    int m = 3;
    for (int ax = 0; ax < 3 && m > 0; ++ax) {
        m = clip(a, m, ax, q.box.hi[ax] + pad, true, b);
        m = m > 0 ? clip(b, m, ax, q.box.lo[ax] - pad, false, a) : 0;
    }
    for (int sideno = 0; sideno < 2; ++sideno) {
        const int k = m > 0 ? clip(a, m, sa, s, sideno == 0, b) : 0;
        Ref piece{q.tri, {}};
        for (int c = 0; c < k; ++c) piece.box.expand(b[static_cast<std::size_t>(c)]);
        if (k == 0) { // rounding: keep the piece's box, cut at s
            piece.box = q.box;
            (sideno == 0 ? piece.box.hi : piece.box.lo)[sa] = s;
        }
        piece.box.lo = piece.box.lo.cwiseMax(q.box.lo) - Vec3::Constant(pad);
        piece.box.hi = piece.box.hi.cwiseMin(q.box.hi) + Vec3::Constant(pad);
        (sideno == 0 ? left : right).push_back(piece);
    }
}
} // namespace

/// The spatial split of a node: the plane through the middle of its longest axis, the straddling
/// triangles cut in two (cut_piece). Kept (left, right filled, the budget charged) when it costs
/// less than the object split, or when the object split's children overlap much (slanted slivers,
/// fans), within the budget of pieces and the growth limit; else left and right stay empty.
void spatial_split(const std::vector<Vec3>& v, const std::vector<std::array<std::int32_t, 3>>& t,
                   const std::vector<Ref>& r, const Aabb& box, const Aabb& ol, const Aabb& orr,
                   Real cost_object, Real pad, std::size_t& budget, std::vector<Ref>& left,
                   std::vector<Ref>& right) {
    constexpr Real kOverlap = 0.1, kGrow = 2.0;
    const std::size_t n = r.size();
    const Vec3 ext = box.hi - box.lo;
    int sa = 0;
    if (ext[1] > ext[sa]) sa = 1;
    if (ext[2] > ext[sa]) sa = 2;
    const Real s = 0.5 * (box.lo[sa] + box.hi[sa]);
    Aabb sl, sr;
    for (const Ref& q : r) {
        if (q.box.hi[sa] <= s) {
            left.push_back(q);
        } else if (q.box.lo[sa] >= s) {
            right.push_back(q);
        } else {
            cut_piece(v, t, q, sa, s, pad, left, right);
        }
    }
    for (const Ref& q : left) grow(sl, q.box);
    for (const Ref& q : right) grow(sr, q.box);
    const std::size_t extra = left.size() + right.size() - n;
    const Real cost_spatial = half_area(sl) * static_cast<Real>(left.size()) +
                              half_area(sr) * static_cast<Real>(right.size());
    // the object split's children overlap much (slanted slivers, fans)
    Aabb both;
    both.lo = ol.lo.cwiseMax(orr.lo);
    both.hi = ol.hi.cwiseMin(orr.hi);
    const bool overlapping = both.valid() && half_area(both) > kOverlap * half_area(box);
    if (!((cost_spatial < cost_object || overlapping) && extra <= budget &&
          (left.size() < n || right.size() < n) &&
          static_cast<Real>(left.size() + right.size()) <= kGrow * static_cast<Real>(n))) {
        left.clear();
        right.clear();
    } else {
        budget -= extra;
    }
}

void TriMesh::build_trees() {
    // A tree of boxes over pieces of triangles: a node is split either by the median of the
    // pieces' centres (each piece goes to one side) or by a plane through the middle of the
    // node that cuts the straddling triangles in two, each part with the box of its own clipped
    // polygon. The plane is taken when it gives the smaller sum of count x box surface, or when
    // the median split's children overlap by more than kOverlap of the node's surface (the
    // axis-aligned boxes of slanted slivers and of fans of triangles about a vertex overlap
    // wholesale), as long as the pieces grow by at most kGrow per split and the patch holds at
    // most kMaxRefsPerTriangle pieces per triangle. Boxes are padded so that rounding in the
    // clipping never makes one smaller than its part of the triangle.
    constexpr std::size_t kLeaf = 8, kMaxRefsPerTriangle = 32;
    trees.assign(patches.size(), {});
    tree_tris.assign(patches.size(), {});
    for (std::size_t p = 0; p < patches.size(); ++p) {
        std::vector<Node>& nodes = trees[p];
        std::vector<std::int32_t>& leaf_tris = tree_tris[p];
        const Real pad = 1e-12 * (patch_box[p].hi - patch_box[p].lo).norm();
        std::vector<Ref> refs;
        refs.reserve(patches[p].size());
        for (std::int32_t k : patches[p]) {
            Ref r{k, {}};
            for (int c = 0; c < 3; ++c) r.box.expand(v[t[k][c]]);
            refs.push_back(r);
        }
        std::size_t budget = kMaxRefsPerTriangle * refs.size() - refs.size();
        struct Job {
            std::int32_t node;
            std::vector<Ref> refs;
            int depth;
        };
        nodes.push_back({});
        std::vector<Job> jobs;
        jobs.push_back({0, std::move(refs), 0});
        while (!jobs.empty()) {
            Job j = std::move(jobs.back());
            jobs.pop_back();
            std::vector<Ref>& r = j.refs;
            const std::size_t n = r.size();
            Aabb box, cbox;
            for (const Ref& q : r) {
                grow(box, q.box);
                cbox.expand(0.5 * (q.box.lo + q.box.hi));
            }
            nodes[static_cast<std::size_t>(j.node)].box = box;
            if (n <= kLeaf || j.depth >= 60) {
                Node& leaf = nodes[static_cast<std::size_t>(j.node)];
                leaf.first = static_cast<std::int32_t>(leaf_tris.size());
                leaf.count = static_cast<std::int32_t>(n);
                for (const Ref& q : r) leaf_tris.push_back(q.tri);
                continue;
            }
            // object split: the median of the centres on their longest axis
            const Vec3 cext = cbox.hi - cbox.lo;
            int axis = 0;
            if (cext[1] > cext[axis]) axis = 1;
            if (cext[2] > cext[axis]) axis = 2;
            const std::size_t half = n / 2;
            auto centre_less = [axis](const Ref& a, const Ref& b) {
                const Real ca = a.box.lo[axis] + a.box.hi[axis],
                           cb = b.box.lo[axis] + b.box.hi[axis];
                return ca < cb || (ca == cb && a.tri < b.tri);
            };
            std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(half), r.end(),
                             centre_less);
            Aabb ol, orr;
            for (std::size_t q = 0; q < n; ++q) grow(q < half ? ol : orr, r[q].box);
            const Real cost_object = half_area(ol) * static_cast<Real>(half) +
                                     half_area(orr) * static_cast<Real>(n - half);
            // spatial split: the middle of the node's longest axis
            std::vector<Ref> left, right;
            if (budget > 0)
                spatial_split(v, t, r, box, ol, orr, cost_object, pad, budget, left, right);
            if (left.empty() && right.empty()) {
                left.assign(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(half));
                right.assign(r.begin() + static_cast<std::ptrdiff_t>(half), r.end());
            }
            const auto l = static_cast<std::int32_t>(nodes.size());
            nodes.push_back({});
            nodes.push_back({});
            nodes[static_cast<std::size_t>(j.node)].left = l;
            nodes[static_cast<std::size_t>(j.node)].right = l + 1;
            const int depth = j.depth + 1;
            r.clear();
            r.shrink_to_fit();
            jobs.push_back({l + 1, std::move(right), depth});
            jobs.push_back({l, std::move(left), depth});
        }
    }
}

TriMesh::Nearest TriMesh::nearest(std::size_t e, const Vec3& x, Real max_d2) const {
    Nearest best;
    best.d2 = max_d2;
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
