#pragma once
// Exact signed distances of a point to convex primitives (pure functions, tested against
// brute-force surface sampling). Convention: d > 0 outside, d < 0 inside; n is the unit normal
// from the closest surface point towards the point (outward when inside the primitive).
#include <gmix/core/types.hpp>

#include <algorithm>
#include <cmath>

namespace gmix::shapes {

/// From a point inside the box [lo, hi]: the nearest face over the axes other than skip (-1:
/// all), if nearer than best; updates best (its distance) and n (its outward normal).
inline void nearest_face(const Vec3& p, const Vec3& lo, const Vec3& hi, int skip, Real& best,
                         Vec3& n) {
    for (int k = 0; k < 3; ++k) {
        if (k == skip) continue;
        const Real a = p[k] - lo[k], b = hi[k] - p[k];
        if (a < best) {
            best = a;
            n = Vec3::Zero();
            n[k] = -1;
        }
        if (b < best) {
            best = b;
            n = Vec3::Zero();
            n[k] = 1;
        }
    }
}

/// Axis-aligned box [lo, hi] in its own frame.
inline Real box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi, Vec3& n) {
    const Vec3 q = p.cwiseMax(lo).cwiseMin(hi);
    const Vec3 d = p - q;
    const Real l = d.norm();
    if (l > 0) {
        n = d / l;
        return l;
    }
    Real best = kInf; // inside: the nearest face
    n = Vec3(-1, 0, 0);
    nearest_face(p, lo, hi, -1, best, n);
    return -best;
}

/// Rounded box: the points within re of the core box [lo + re, hi - re] (every edge and corner
/// rounded with radius re; 0 <= re <= half the smallest extent; re = 0 is the sharp box), so the
/// normal turns continuously around edges and tips. Side memory: with thin in {0, 1, 2} and side
/// = +1 or -1 (the side of that axis the sphere came from), a point that projects onto the
/// core's footprint in the other two axes and lies behind the remembered face is measured from
/// it, however deep (the normal never flips when the centre passes the mid-plane), unless a way
/// out through an edge face of the core (the tip, the root, an axial end) is shorter: the far
/// face is never an exit. side = 0: no memory. The remembered side itself is kept up to date by
/// box_side_after.
inline Real rounded_box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi, Real re, Vec3& n,
                                 int thin = -1, int side = 0) {
    const Vec3 clo = lo.array() + re, chi = hi.array() - re;
    if (side != 0 && thin >= 0) {
        bool foot = true;
        for (int k = 0; k < 3; ++k)
            if (k != thin) foot = foot && p[k] >= clo[k] && p[k] <= chi[k];
        if (foot) {
            const Real face = side > 0 ? chi[thin] : clo[thin];
            const Real w = side * (p[thin] - face); // >= 0: in front of the remembered face
            n = Vec3::Zero();
            n[thin] = side;
            if (w >= 0) return w - re;
            Real best = -w; // behind it: the shortest way out that is not the far face
            nearest_face(p, clo, chi, thin, best, n);
            return -best - re;
        }
    }
    return box_distance(p, clo, chi, n) - re;
}

/// The side of a thin box (axis thin) to remember after a query at p, given the remembered side
/// (0: none). A centre outside the core's footprint that is clear of the core's slab along the
/// thin axis has gone around an edge or the tip: it is not behind the box, and its own side
/// replaces the remembered one. Inside the footprint (where the memory acts) or in line with the
/// slab beyond an edge, the remembered side stays.
inline int box_side_after(const Vec3& p, const Vec3& lo, const Vec3& hi, Real re, int thin,
                          int side) {
    const Vec3 clo = lo.array() + re, chi = hi.array() - re;
    bool foot = true;
    for (int k = 0; k < 3; ++k)
        if (k != thin) foot = foot && p[k] >= clo[k] && p[k] <= chi[k];
    if (foot) return side;
    if (p[thin] > chi[thin]) return 1;
    if (p[thin] < clo[thin]) return -1;
    return side;
}

/// Solid finite cylinder of radius R about the z axis, z0 <= z <= z1.
inline Real cylinder_distance(const Vec3& p, Real R, Real z0, Real z1, Vec3& n) {
    const Real r = std::hypot(p.x(), p.y());
    const Vec3 er = r > 0 ? Vec3(p.x() / r, p.y() / r, 0) : Vec3(1, 0, 0);
    const Real dr = r - R;                            // radial excess
    const Real dz = std::max(z0 - p.z(), p.z() - z1); // axial excess
    if (dr <= 0 && dz <= 0) {                         // inside
        if (dr >= dz) {
            n = er;
            return dr;
        }
        n = p.z() < 0.5 * (z0 + z1) ? Vec3(0, 0, -1) : Vec3(0, 0, 1);
        return dz;
    }
    if (dz <= 0) {
        n = er;
        return dr;
    }
    const Real sz = p.z() < z0 ? -1.0 : 1.0;
    if (dr <= 0) {
        n = Vec3(0, 0, sz);
        return dz;
    }
    const Vec3 v = dr * er + Vec3(0, 0, sz * dz); // to the rim
    const Real l = v.norm();
    n = v / l;
    return l;
}

/// Cylinder with its two rims rounded with radius re (0 <= re <= min(R, (z1 - z0) / 2)).
inline Real rounded_cylinder_distance(const Vec3& p, Real R, Real z0, Real z1, Real re, Vec3& n) {
    return cylinder_distance(p, R - re, z0 + re, z1 - re, n) - re;
}

} // namespace gmix::shapes
