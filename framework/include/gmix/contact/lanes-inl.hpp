// The lane-generic contact arithmetic (see lanes.hpp). No include guard and no namespace: it is
// included once inside gmix::lanes for one lane (V = Real), and once per instruction set inside a
// vectorised translation unit's target namespace (Highway's foreach_target), so that every target
// compiles its own copy with its own instructions.

/// Three lanes-wide components.
template <class V>
struct V3 {
    V x, y, z;
};

template <class V>
inline V3<V> operator+(const V3<V>& a, const V3<V>& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class V>
inline V3<V> operator-(const V3<V>& a, const V3<V>& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
/// s * a, component-wise.
template <class V>
inline V3<V> scale(const V& s, const V3<V>& a) {
    return {s * a.x, s * a.y, s * a.z};
}
template <class V>
inline V3<V> neg(const V3<V>& a) {
    return {Neg(a.x), Neg(a.y), Neg(a.z)};
}
/// (a.x b.x + a.y b.y) + a.z b.z
template <class V>
inline V dot(const V3<V>& a, const V3<V>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class V>
inline V3<V> cross(const V3<V>& a, const V3<V>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class M, class V>
inline V3<V> select(const M& m, const V3<V>& a, const V3<V>& b) {
    return {IfThenElse(m, a.x, b.x), IfThenElse(m, a.y, b.y), IfThenElse(m, a.z, b.z)};
}
template <class M, class V>
inline V3<V> select_zero(const M& m, const V3<V>& a) {
    return {IfThenElseZero(m, a.x), IfThenElseZero(m, a.y), IfThenElseZero(m, a.z)};
}

/// The kinematics of a particle pair in contact, from j to i: unit normal, overlap, effective
/// radius and mass, normal and tangential relative velocity at the contact point, relative spin.
template <class V>
struct PairKinematics {
    V3<V> n;
    V delta, rstar, mstar, vn;
    V3<V> vt, wrel;
};

/// The kernel's pair kinematics, the formula every contact pipeline shares (so that a fused,
/// vectorised pass gives the batch path's bits): n = d / |d| (d = x_i - x_j; +z when the centres
/// coincide), delta = R_i + R_j - |d|, R* = R_i R_j / (R_i + R_j), m* = m_i m_j / (m_i + m_j), the
/// contact-point velocity v_i - v_j + w_i x (-(R_i - delta/2) n) - w_j x ((R_j - delta/2) n)
/// split into v_n = v.n and v_t = v - v_n n. Without rotation the spins are ignored.
template <class D, class V = decltype(Set(D{}, Real(0)))>
inline PairKinematics<V> pair_kinematics(D d, const V3<V>& xi, const V3<V>& xj, V ri, V rj, V mi,
                                         V mj, const V3<V>& vi, const V3<V>& vj, const V3<V>* wi,
                                         const V3<V>* wj) {
    PairKinematics<V> k;
    const V3<V> dx = xi - xj;
    const V rs = ri + rj;
    const V dist = Sqrt(dot(dx, dx));
    const auto apart = dist > Set(d, 0);
    const V inv = Set(d, 1) / dist;
    k.n = {IfThenElseZero(apart, dx.x * inv), IfThenElseZero(apart, dx.y * inv),
           IfThenElse(apart, dx.z * inv, Set(d, 1))};
    k.delta = rs - dist;
    k.rstar = ri * rj / rs;
    k.mstar = mi * mj / (mi + mj);
    V3<V> vc = vi - vj;
    if (wi) {
        const V half = Set(d, 0.5) * k.delta;
        const V3<V> ca = cross(*wi, scale(Neg(ri - half), k.n));
        const V3<V> cb = cross(*wj, scale(rj - half, k.n));
        vc = vc + (ca - cb);
        k.wrel = *wi - *wj;
    }
    k.vn = dot(vc, k.n);
    k.vt = vc - scale(k.vn, k.n);
    return k;
}

// ------------------------------------------------------------ the history-spring update
// Shared by every law with a tangential or rolling spring (mindlin, rolling, the linear
// tangential law): rotate the spring into the current tangent plane, add the increment, then
// the Coulomb bound.

/// Rotate a history spring into the plane normal to n (rescale: keep its length).
template <class D, class V>
inline V3<V> rotate_into_plane(D d, V3<V> xi, const V3<V>& n, bool rescale) {
    const V len2 = dot(xi, xi);
    xi = xi - scale(dot(xi, n), n);
    if (!rescale) return xi;
    const V nl2 = dot(xi, xi);
    const auto keep = And(nl2 > Set(d, 1e-24), len2 > Set(d, 0));
    return select(keep, scale(Sqrt(len2 / nl2), xi), xi);
}

/// A history spring k xi with a dashpot gamma v under the Coulomb bound mu F_n; the force on i.
/// spring test: cap mu max(F_n, 0) on the spring force alone; while sliding the dashpot is
/// dropped and xi = -F/k; while sticking the total is clipped to the cap with the spring
/// untouched. total test: cap mu |F_n| on spring + dashpot, reset xi = -(F + gamma v)/k.
template <class D, class V>
inline V3<V> coulomb_spring(D d, bool total, V k, V gamma, V mu, V fn, V3<V>& xi, const V3<V>& v) {
    const V zero = Set(d, 0);
    const V3<V> trial = scale(Neg(k), xi) - scale(gamma, v);
    const V tl = Sqrt(dot(trial, trial));
    if (total) {
        const V cap = mu * IfThenElse(fn > zero, fn, Neg(fn));
        const auto slide = tl > cap;
        const V3<V> f = select(slide, scale(cap / tl, trial), trial);
        xi = select(slide, scale(Set(d, 1) / k, neg(f + scale(gamma, v))), xi);
        return f;
    }
    const V cap = mu * IfThenElseZero(fn > zero, fn);
    const V fs = k * Sqrt(dot(xi, xi));
    const auto slide = fs > cap;
    const V3<V> xs = scale(cap / fs, xi);
    const V3<V> stick = select(tl > cap, scale(cap / tl, trial), trial);
    const V3<V> f = select(slide, scale(Neg(k), xs), stick);
    xi = select(slide, xs, xi);
    return f;
}
