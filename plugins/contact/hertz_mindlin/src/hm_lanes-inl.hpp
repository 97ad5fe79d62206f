// The Hertz-Mindlin-rolling laws, lane-generic (no include guard, no namespace): included in
// gmix::hm::lane for one lane (hm_lanes.hpp) and per instruction set in the fused pass. The
// history-spring update they share with other laws (rotate_into_plane, coulomb_spring) is the
// kernel's, in gmix/contact/lanes-inl.hpp.

/// Hertz normal force 4/3 E* s delta - gamma_n v_n (s = sqrt(R* delta), q = sqrt(s m*)).
template <class D, class V>
inline V hertz_normal(D d, bool clamp, V Estar, V damp_n, V delta, V s, V q, V vn) {
    const V gn = damp_n * q;
    const V fn = Set(d, 4.0 / 3.0) * Estar * s * delta - gn * vn;
    if (!clamp) return fn;
    return IfThenElseZero(fn > Set(d, 0), fn);
}

/// Mindlin tangential force on i (spring 8 G* s c_t); updates the spring xi.
template <class D, class V>
inline V3<V> mindlin(D d, bool total, bool damping, bool rescale, V ct, V mu, V Gstar, V damp_t,
                     V3<V>& xi, const V3<V>& n, const V3<V>& vt, V s, V q, V fn, V dt) {
    const V st = Set(d, 8) * Gstar * s;
    xi = rotate_into_plane(d, xi, n, rescale);
    xi = xi + scale(dt, vt);
    const auto live = And(st > Set(d, 0), fn != Set(d, 0));
    const V gt = damping ? damp_t * q : Set(d, 0);
    const V3<V> f = coulomb_spring(d, total, ct * st, gt, mu, fn, xi, vt);
    xi = select_zero(live, xi);
    return select_zero(live, f);
}

/// Rolling resistance (Luding): the torque on i (-torque on j); updates the spring xr.
template <class D, class V>
inline V3<V> rolling(D d, bool total, V lever, V mu_r, V Gstar, V damp_r, V3<V>& xr, const V3<V>& n,
                     const V3<V>& wrel, V s, V q, V fn, V dt) {
    const V kr = Set(d, 8) * Gstar * s;
    const V3<V> vr = scale(Neg(lever), cross(n, wrel));
    xr = rotate_into_plane(d, xr, n, true);
    xr = xr + scale(dt, vr);
    const auto live = And(kr > Set(d, 0), fn != Set(d, 0));
    const V3<V> f = coulomb_spring(d, total, kr, damp_r * q, mu_r, fn, xr, vr);
    xr = select_zero(live, xr);
    return select_zero(live, scale(lever, cross(n, f)));
}
