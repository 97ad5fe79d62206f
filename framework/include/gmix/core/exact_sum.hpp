#pragma once
// ExactSum: a sum of doubles that is exact and so independent of the order of its terms (and of
// how they are split over threads or processes). Every finite double is an integer multiple of
// 2^-1074; the accumulator holds that integer in 32-bit digits kept in 64-bit limbs, so that one
// addition touches three limbs without a carry, and the carries are propagated only every 2^29
// additions and when the value is read. The value read is a function of the exact sum alone
// (its digits in a canonical form), so any order of the same terms gives the same bits; it is
// within an ulp or two of the correctly rounded sum. Non-finite terms give NaN or the infinity
// of their sign, as a plain sum of them would.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace gmix {

class ExactSum {
public:
    static constexpr int kDigitBits = 32;
    static constexpr int kLimbs = 67; // (1074 + 1024) / 32 rounded up, plus two for the carries

    void add(double x) {
        // x = (-1)^sign m 2^(p - 1074) with m < 2^53 an integer: read off its bits
        const auto u = std::bit_cast<std::uint64_t>(x);
        const auto biased = static_cast<int>((u >> 52) & 0x7ff);
        std::uint64_t m = u & ((std::uint64_t{1} << 52) - 1);
        if (biased == 0x7ff) {
            if (m != 0)
                nan_ = true;
            else if (u >> 63)
                neg_inf_ = true;
            else
                pos_inf_ = true;
            return;
        }
        if (biased == 0 && m == 0) return;
        int p = 0; // a subnormal: m 2^-1074
        if (biased > 0) {
            m |= std::uint64_t{1} << 52;
            p = biased - 1;
        }
        const int k = p / kDigitBits, s = p % kDigitBits;
        // m 2^s in three digits, from its low 32 and high 21 bits (d1 may reach 2^33)
        const std::uint64_t lo = (m & kMask) << s, hi = (m >> 32) << s;
        const auto d0 = static_cast<std::int64_t>(lo & kMask);
        const auto d1 = static_cast<std::int64_t>((lo >> 32) + (hi & kMask));
        const auto d2 = static_cast<std::int64_t>(hi >> 32);
        if (!(u >> 63)) {
            limb_[k] += d0;
            limb_[k + 1] += d1;
            limb_[k + 2] += d2;
        } else {
            limb_[k] -= d0;
            limb_[k + 1] -= d1;
            limb_[k + 2] -= d2;
        }
        if (++pending_ >= kMaxPending) normalize();
    }

    /// Add another accumulator (another thread's or process's share): exact.
    void add(const ExactSum& o) {
        ExactSum b = o;
        b.normalize();
        normalize();
        for (int k = 0; k < kLimbs; ++k) limb_[k] += b.limb_[k];
        nan_ = nan_ || b.nan_;
        pos_inf_ = pos_inf_ || b.pos_inf_;
        neg_inf_ = neg_inf_ || b.neg_inf_;
        pending_ = 1;
        normalize();
    }

    /// The sum: the same bits for any order of the same terms.
    double value() const {
        if (nan_ || (pos_inf_ && neg_inf_)) return std::numeric_limits<double>::quiet_NaN();
        if (pos_inf_) return std::numeric_limits<double>::infinity();
        if (neg_inf_) return -std::numeric_limits<double>::infinity();
        ExactSum c = *this;
        c.normalize();
        // sign and magnitude: a negative sum is negated digit by digit (with its borrow)
        const bool neg = c.limb_[kLimbs - 1] < 0;
        if (neg) {
            std::int64_t borrow = 0;
            for (int k = 0; k < kLimbs; ++k) {
                std::int64_t d = -c.limb_[k] - borrow;
                borrow = 0;
                if (d < 0 && k + 1 < kLimbs) {
                    d += std::int64_t{1} << kDigitBits;
                    borrow = 1;
                }
                c.limb_[k] = d;
            }
        }
        // the three digits from the top carry more than the 53 bits of a double
        int top = kLimbs - 1;
        while (top >= 0 && c.limb_[top] == 0) --top;
        if (top < 0) return 0.0;
        double v = 0;
        for (int k = top; k >= 0 && k >= top - 2; --k)
            v += std::ldexp(static_cast<double>(c.limb_[k]), k * kDigitBits - 1074);
        return neg ? -v : v;
    }

    void clear() { *this = ExactSum{}; }

    /// The limbs in canonical form, and an accumulator from limbs: a reduction across
    /// processes sums the limbs as integers (exact for fewer than 2^30 shares).
    std::array<std::int64_t, kLimbs> limbs() const {
        ExactSum c = *this;
        c.normalize();
        return c.limb_;
    }
    static ExactSum from_limbs(const std::array<std::int64_t, kLimbs>& l) {
        ExactSum s;
        s.limb_ = l;
        s.pending_ = 1;
        return s;
    }

private:
    static constexpr std::uint64_t kMask = 0xffffffffu;
    static constexpr int kMaxPending = 1 << 29; // each addition adds < 2^33 to a limb

    void normalize() {
        // digits 0 .. 2^32 - 1 below the top limb, which keeps the sign: a canonical form
        for (int k = 0; k + 1 < kLimbs; ++k) {
            const std::int64_t carry = limb_[k] >> kDigitBits; // floor division
            limb_[k] -= carry * (std::int64_t{1} << kDigitBits);
            limb_[k + 1] += carry;
        }
        pending_ = 0;
    }

    std::array<std::int64_t, kLimbs> limb_{};
    int pending_ = 0;
    bool nan_ = false, pos_inf_ = false, neg_inf_ = false;
};

} // namespace gmix
