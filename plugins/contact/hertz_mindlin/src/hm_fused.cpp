// The fused particle-pair pass of hertz_mindlin_rolling, compiled once per instruction set
// (Highway's foreach_target: AVX-512, AVX2, SSE4 and a portable one, EMU128 or, with GCC before
// 12.3, where Highway finds EMU128 broken, one-lane SCALAR) and chosen at run time.
// The laws are those of the batch path (hm_lanes.hpp), on Highway vectors; this file is compiled
// without floating-point contraction, so every target gives the batch path's bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "hm_fused.cpp"
#define HWY_COMPILE_ALL_ATTAINABLE
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>

#include "hm_fused.hpp"

#include <algorithm>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace gmix::hm::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
// this target's copy of the lane-generic kinematics and laws
namespace lanes {
#include <gmix/contact/lanes-inl.hpp>
} // namespace lanes
namespace lane {
using namespace lanes;
#include "hm_lanes-inl.hpp"
} // namespace lane

namespace {
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using DI = hn::RebindToSigned<D>;
using VI = hn::Vec<DI>;
using lanes::V3;

/// Lane indices of one vector of entries [t, t + cnt): the tail repeats the last entry, whose
/// lanes then compute and store the same values as its own lane.
VI load_index(const Index* p, std::size_t cnt) {
    const DI di;
    const hn::Rebind<std::int32_t, D> d32;
    if (cnt == hn::Lanes(di)) return hn::PromoteTo(di, hn::LoadU(d32, p));
    HWY_ALIGN std::int32_t buf[HWY_MAX_BYTES / sizeof(double)];
    for (std::size_t l = 0; l < hn::Lanes(di); ++l) buf[l] = p[std::min(l, cnt - 1)];
    return hn::PromoteTo(di, hn::Load(d32, buf));
}

V3<V> gather3(const Real* base, const VI& i3) {
    const D d;
    return {hn::GatherIndex(d, base, i3), hn::GatherIndex(d, base + 1, i3),
            hn::GatherIndex(d, base + 2, i3)};
}

void scatter3(const V3<V>& v, Real* base, const VI& i3) {
    const D d;
    hn::ScatterIndex(v.x, d, base, i3);
    hn::ScatterIndex(v.y, d, base + 1, i3);
    hn::ScatterIndex(v.z, d, base + 2, i3);
}

VI times3(const VI& i) {
    return hn::Add(hn::Add(i, i), i);
}

void store1(const V& v, Real* out, std::size_t cnt) {
    const D d;
    if (cnt == hn::Lanes(d)) return hn::StoreU(v, d, out);
    HWY_ALIGN Real buf[HWY_MAX_BYTES / sizeof(double)];
    hn::Store(v, d, buf);
    std::memcpy(out, buf, cnt * sizeof(Real));
}

void store3(const V3<V>& v, Vec3* out, std::size_t cnt) {
    const D d;
    Real* o = out->data();
    if (cnt == hn::Lanes(d)) return hn::StoreInterleaved3(v.x, v.y, v.z, d, o);
    HWY_ALIGN Real buf[3 * HWY_MAX_BYTES / sizeof(double)];
    hn::StoreInterleaved3(v.x, v.y, v.z, d, buf);
    std::memcpy(o, buf, 3 * cnt * sizeof(Real));
}

/// One vector of contacts [t, t + cnt): the batch path's kinematics, laws and sums.
void one_vector(const FusedLaw& L, FusedPairs& F, std::size_t t, std::size_t cnt) {
    const D d;
    const VI i = load_index(F.i + t, cnt), j = load_index(F.j + t, cnt);
    const VI i3 = times3(i), j3 = times3(j), r3 = times3(load_index(F.row + t, cnt));
    const VI q8 = hn::ShiftLeft<3>(load_index(F.pair + t, cnt));
    const V ri = hn::GatherIndex(d, F.radius, i), rj = hn::GatherIndex(d, F.radius, j);
    const V3<V> wi = gather3(F.omega, i3), wj = gather3(F.omega, j3);
    const lanes::PairKinematics<V> k = lanes::pair_kinematics(
        d, gather3(F.x, i3), gather3(F.x, j3), ri, rj, hn::GatherIndex(d, F.mass, i),
        hn::GatherIndex(d, F.mass, j), gather3(F.v, i3), gather3(F.v, j3), &wi, &wj);
    // one species pair (one species): its values broadcast, not gathered
    auto field = [&](FusedLaw::Field f) {
        return L.one_pair ? hn::Set(d, L.table[f]) : hn::GatherIndex(d, L.table.data() + f, q8);
    };
    const V zero = hn::Zero(d), dt = hn::Set(d, F.dt);
    const V s = hn::Sqrt(k.rstar * k.delta), q = hn::Sqrt(s * k.mstar);
    const V fn = zero + lane::hertz_normal(d, L.clamp, field(FusedLaw::Estar),
                                           field(FusedLaw::damp_n), k.delta, s, q, k.vn);
    Real* ht = F.history[L.hist_t];
    Real* hr = F.history[L.hist_r];
    V3<V> xi = gather3(ht, r3), xr = gather3(hr, r3);
    const V3<V> zero3{zero, zero, zero};
    const V3<V> ft = zero3 + lane::mindlin(d, L.total_t, L.damping, L.rescale, hn::Set(d, L.ct),
                                           field(FusedLaw::mu), field(FusedLaw::Gstar),
                                           field(FusedLaw::damp_t), xi, k.n, k.vt, s, q, fn, dt);
    const V lever = L.two_rstar ? k.rstar + k.rstar : k.rstar;
    const V3<V> tr =
        zero3 + lane::rolling(d, L.total_r, lever, field(FusedLaw::mu_r), field(FusedLaw::Gstar),
                              field(FusedLaw::damp_r), xr, k.n, k.wrel, s, q, fn, dt);
    scatter3(xi, ht, r3);
    scatter3(xr, hr, r3);
    const V half = hn::Set(d, 0.5) * k.delta;
    const V3<V> c = lanes::cross(k.n, ft);
    store1(k.delta, F.overlap + t, cnt);
    store1(k.rstar, F.rstar + t, cnt);
    store3(lanes::scale(fn, k.n) + ft, F.force + t, cnt);
    store3(lanes::scale(hn::Neg(ri - half), c) + tr, F.torque_i + t, cnt);
    store3(lanes::scale(hn::Neg(rj - half), c) - tr, F.torque_j + t, cnt);
}
} // namespace

void FusedPass(const FusedLaw& L, FusedPairs& F) {
    const std::size_t N = hn::Lanes(D());
    for (std::size_t t = 0; t < F.n; t += N) one_vector(L, F, t, std::min(N, F.n - t));
}

} // namespace gmix::hm::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gmix::hm {

std::vector<FusedTarget> fused_targets() {
    const std::int64_t have = hwy::SupportedTargets();
    std::vector<FusedTarget> t;
    auto add = [&](std::int64_t bit, const char* name, void (*fn)(const FusedLaw&, FusedPairs&)) {
        // the portable targets are plain C++: every machine runs them (Highway does not list
        // them among the supported targets once a better one is there)
        if ((have & bit) || bit == HWY_EMU128 || bit == HWY_SCALAR) t.push_back({name, fn});
    };
#if HWY_TARGETS & HWY_AVX3
    add(HWY_AVX3, "avx3", &N_AVX3::FusedPass);
#endif
#if HWY_TARGETS & HWY_AVX2
    add(HWY_AVX2, "avx2", &N_AVX2::FusedPass);
#endif
#if HWY_TARGETS & HWY_SSE4
    add(HWY_SSE4, "sse4", &N_SSE4::FusedPass);
#endif
#if HWY_TARGETS & HWY_EMU128
    add(HWY_EMU128, "emu128", &N_EMU128::FusedPass);
#endif
#if HWY_TARGETS & HWY_SCALAR
    add(HWY_SCALAR, "scalar", &N_SCALAR::FusedPass);
#endif
    return t;
}

} // namespace gmix::hm
#endif
