#pragma once
// Triangle meshes for walls: STL reading, welding, topology, patches and the exact
// sphere-triangle distance. A patch is a connected set of triangles whose neighbours meet at
// less than the feature angle; each patch is one element of the geometry, so a particle has at
// most one contact per patch, and a contact keeps its history while it slides across the
// triangles of a patch.
#include <gmix/core/types.hpp>

#include <array>
#include <string>
#include <vector>

namespace gmix {

/// Closest point on the triangle (a, b, c) to p and where it lies: 0 the face, 1-3 the vertex
/// a, b, c, 4-6 the edge ab, bc, ca.
struct Closest {
    Vec3 q = Vec3::Zero();
    int region = 0;
};
Closest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

struct TriMesh {
    std::vector<Vec3> v;                        // welded vertices (m)
    std::vector<std::array<std::int32_t, 3>> t; // triangles, vertex indices
    // topology (build())
    std::vector<std::array<std::int32_t, 3>> nb; // triangle across edge 0 (v0v1), 1, 2; -1: open
    std::vector<std::vector<std::int32_t>> at_vertex; // triangles around each vertex
    std::vector<std::int32_t> patch_of;               // per triangle
    std::vector<std::vector<std::int32_t>> patches;   // triangles of each patch
    std::vector<Aabb> patch_box;
    std::vector<char> flip; // per triangle: its winding is turned to agree with its patch
    std::size_t open_edges = 0, flipped_edges = 0;
    /// A bounding-box tree over the triangles of each patch (leaves of a few triangles or
    /// pieces of triangles; a long triangle may be listed in several leaves).
    struct Node {
        Aabb box;
        std::int32_t left = -1, right = -1; // children; -1: a leaf
        std::int32_t first = 0, count = 0;  // leaf: tree_tris[first, first + count)
    };
    std::vector<std::vector<Node>> trees;
    std::vector<std::vector<std::int32_t>> tree_tris;

    /// The nearest point of patch e to x: its triangle (the lowest index among exact ties, as a
    /// scan of the patch in index order would find), the point and where it lies, the squared
    /// distance. Only points nearer than sqrt(max_d2) are sought: if there is none, tri is -1
    /// and d2 is max_d2.
    struct Nearest {
        std::int32_t tri = -1;
        Closest c;
        Real d2 = kInf;
    };
    Nearest nearest(std::size_t e, const Vec3& x, Real max_d2 = kInf) const;

    /// Topology and patches; throws ConfigError on degenerate triangles (area below
    /// min_area) or edges shared by more than two triangles.
    void build(Real feature_angle_deg, Real min_area);
    Vec3 normal(std::size_t tri) const;
    /// The normal of tri turned to the orientation its patch agrees on (the winding of the
    /// patch's lowest triangle), so neighbours that disagree in the file still agree here.
    Vec3 patch_normal(std::size_t tri) const;

private:
    void build_trees();
};

/// Reads an ASCII or binary STL file; vertices that are equal in the file are welded.
/// Throws ConfigError naming the file (and the line, for ASCII).
TriMesh read_stl(const std::string& path);

} // namespace gmix
