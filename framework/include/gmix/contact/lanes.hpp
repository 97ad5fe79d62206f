#pragma once
// Lane-generic arithmetic for contact code written once and run on one contact (V = Real) or on
// a vector of contacts (V = a SIMD vector type such as Highway's Vec<D>).
//
// A function written against this header uses only +, -, *, / and comparisons on V, and the free
// functions Neg, Sqrt, IfThenElse, IfThenElseZero, And, Or and Set(tag, value). For V = Real the
// tag is Lane1 and the overloads below apply; for a SIMD type they are found by argument-dependent
// lookup in the vector library's namespace. Every operation is a single IEEE operation (no fused
// multiply-add, no approximate reciprocal), so a scalar and a vector evaluation of the same code
// give the same bits when the translation unit is compiled without floating-point contraction
// (-ffp-contract=off).
#include <gmix/core/types.hpp>

#include <cmath>

namespace gmix::lanes {

/// The tag of one lane: V = Real, masks are bool.
struct Lane1 {};

inline Real Set(Lane1, Real v) {
    return v;
}
inline Real Neg(Real v) {
    return -v;
}
inline Real Sqrt(Real v) {
    return std::sqrt(v);
}
inline Real IfThenElse(bool m, Real a, Real b) {
    return m ? a : b;
}
inline Real IfThenElseZero(bool m, Real a) {
    return m ? a : Real(0);
}
inline bool And(bool a, bool b) {
    return a && b;
}
inline bool Or(bool a, bool b) {
    return a || b;
}

#include <gmix/contact/lanes-inl.hpp> // IWYU pragma: export

inline V3<Real> v3(const Vec3& a) {
    return {a.x(), a.y(), a.z()};
}
inline Vec3 vec3(const V3<Real>& a) {
    return {a.x, a.y, a.z};
}

} // namespace gmix::lanes
