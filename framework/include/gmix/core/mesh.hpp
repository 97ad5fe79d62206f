#pragma once
// Mesh: a small triangle set describing a geometry's surfaces at one time, for pictures and the
// trajectory file (not used for contacts, which are exact). Vertices in m, world frame.
#include <gmix/core/types.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace gmix {

struct Mesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::int32_t, 3>> triangles;

    void clear() {
        vertices.clear();
        triangles.clear();
    }
    /// Cylinder about the z axis, radius R, z0..z1, n sides; caps: closed ends.
    void add_cylinder(Real R, Real z0, Real z1, int n, bool caps) {
        const auto b = static_cast<std::int32_t>(vertices.size());
        for (int k = 0; k < n; ++k) {
            const Real a = 2 * std::numbers::pi * k / n;
            vertices.emplace_back(R * std::cos(a), R * std::sin(a), z0);
            vertices.emplace_back(R * std::cos(a), R * std::sin(a), z1);
        }
        for (int k = 0; k < n; ++k) {
            const std::int32_t i0 = b + 2 * k, i1 = b + 2 * ((k + 1) % n);
            triangles.push_back({i0, i1, i0 + 1});
            triangles.push_back({i1, i1 + 1, i0 + 1});
        }
        if (!caps) return;
        const auto c0 = static_cast<std::int32_t>(vertices.size());
        vertices.emplace_back(0, 0, z0);
        vertices.emplace_back(0, 0, z1);
        for (int k = 0; k < n; ++k) {
            const std::int32_t i0 = b + 2 * k, i1 = b + 2 * ((k + 1) % n);
            triangles.push_back({c0, i1, i0});
            triangles.push_back({c0 + 1, i0 + 1, i1 + 1});
        }
    }
    /// Box from its 8 corners, indexed by bits (x: 1, y: 2, z: 4) of the local frame.
    void add_box(const std::array<Vec3, 8>& c) {
        const auto b = static_cast<std::int32_t>(vertices.size());
        vertices.insert(vertices.end(), c.begin(), c.end());
        static constexpr int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                        {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (const auto& q : f) {
            triangles.push_back({b + q[0], b + q[1], b + q[2]});
            triangles.push_back({b + q[0], b + q[2], b + q[3]});
        }
    }
};

} // namespace gmix
