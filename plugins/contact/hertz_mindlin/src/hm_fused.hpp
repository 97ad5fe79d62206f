#pragma once
// The fused particle-pair pass of hertz_mindlin_rolling: kinematics, the three laws and each
// contact's force and torques in one pass over vector lanes (Highway, chosen at run time).
#include <gmix/contact/batch.hpp>

#include <string>
#include <vector>

namespace gmix::hm {

/// What the fused pass needs of the three laws, gathered at bind.
struct FusedLaw {
    static constexpr std::size_t kFields = 8; // per species pair, in this order:
    enum Field { Estar, damp_n, Gstar, damp_t, mu, mu_r, damp_r };
    std::vector<Real> table; // n_pairs * kFields
    bool clamp = false, total_t = false, damping = true, rescale = true, total_r = false,
         two_rstar = false, one_pair = false;
    Real ct = 1;
    int hist_t = -1, hist_r = -1; // history columns of the tangential and rolling springs
};

/// One instruction set the pass was compiled for and this machine runs.
struct FusedTarget {
    std::string name; // lower case: avx3, avx2, sse4, emu128 or scalar
    void (*run)(const FusedLaw&, FusedPairs&) = nullptr;
};

/// The targets this machine supports, best first (never empty: the portable one runs anywhere).
std::vector<FusedTarget> fused_targets();

} // namespace gmix::hm
