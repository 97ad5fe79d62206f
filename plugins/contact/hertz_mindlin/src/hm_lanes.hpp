#pragma once
// The Hertz-Mindlin-rolling laws written once, lane-generic (gmix/contact/lanes.hpp): the batch
// path evaluates them on one contact (V = Real), the fused pass on a vector of contacts. Branches
// are masks, so both give the same bits on every instruction set.
#include <gmix/contact/lanes.hpp>

namespace gmix::hm {

inline constexpr Real kDampPrefactor = 1.8257418583505538; // 2 sqrt(5/6)

/// Per pair, the damping prefactor times the root of the stiffness factor, so that the three
/// dashpots share one square root q = sqrt(s m*) (s = sqrt(R* delta)):
/// gamma_n = -2 sqrt(5/6) beta sqrt(2 E* s m*) = damp_n q, gamma_t = damp_t q (8 G*), and the
/// rolling one f_r damp_t q.
inline Real damp_factor(Real beta, Real stiffness_factor) {
    return -kDampPrefactor * beta * std::sqrt(stiffness_factor);
}

namespace lane {
using namespace gmix::lanes;

#include "hm_lanes-inl.hpp"

} // namespace lane
} // namespace gmix::hm
