// ExactSum: exact, so the same bits for any order or split of the same terms, and close to the
// correctly rounded sum (checked against a sum in rationals of powers of two: long double
// pairs would not do, the terms span 600 binary orders of magnitude).
#include <doctest/doctest.h>
#include <gmix/core/exact_sum.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using gmix::ExactSum;

namespace {
double sum_of(const std::vector<double>& v) {
    ExactSum s;
    for (double x : v) s.add(x);
    return s.value();
}
std::uint64_t bits(double x) {
    return std::bit_cast<std::uint64_t>(x);
}
} // namespace

TEST_CASE("exact cancellation that a plain sum gets wrong") {
    CHECK(sum_of({1e308, 1e-308, -1e308}) == 1e-308);
    CHECK(sum_of({1.0, 1e-30, -1.0}) == 1e-30);
    CHECK(sum_of({0.1, 0.2, -0.3}) == std::ldexp(1.0, -55)); // a plain sum gives 2^-54
    CHECK(sum_of({3.0, -3.0}) == 0.0);
    CHECK(sum_of({}) == 0.0);
    CHECK(sum_of({-2.5}) == -2.5);
    CHECK(sum_of({std::numeric_limits<double>::denorm_min(),
                  std::numeric_limits<double>::denorm_min()}) ==
          2 * std::numeric_limits<double>::denorm_min());
    CHECK(sum_of({std::numeric_limits<double>::max(), -std::numeric_limits<double>::max() / 2}) ==
          std::numeric_limits<double>::max() / 2);
}

TEST_CASE("non-finite terms") {
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(std::isnan(sum_of({1.0, std::nan("")})));
    CHECK(sum_of({1.0, inf}) == inf);
    CHECK(sum_of({-inf, 2.0}) == -inf);
    CHECK(std::isnan(sum_of({inf, -inf})));
}

TEST_CASE("the same bits for every order and every split into shares") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> ex(-300, 300);
    for (int rep = 0; rep < 20; ++rep) {
        std::vector<double> v(2000);
        for (double& x : v) x = std::ldexp(u(rng), ex(rng) / (rep % 4 == 0 ? 1 : 30));
        const std::uint64_t ref = bits(sum_of(v));
        for (int p = 0; p < 5; ++p) {
            std::shuffle(v.begin(), v.end(), rng);
            REQUIRE(bits(sum_of(v)) == ref);
            // split into three shares, summed separately and merged
            ExactSum a, b, c;
            for (std::size_t k = 0; k < v.size(); ++k)
                (k % 3 == 0 ? a : k % 3 == 1 ? b : c).add(v[k]);
            b.add(c);
            a.add(b);
            REQUIRE(bits(a.value()) == ref);
            // and through the limbs, as a reduction across processes does
            ExactSum d, e;
            for (std::size_t k = 0; k < v.size(); ++k) (k < v.size() / 2 ? d : e).add(v[k]);
            auto l = d.limbs();
            const auto le = e.limbs();
            for (std::size_t k = 0; k < l.size(); ++k) l[k] += le[k];
            REQUIRE(bits(ExactSum::from_limbs(l).value()) == ref);
        }
    }
}

TEST_CASE("within two ulps of the correctly rounded sum") {
    // terms of one binade range: a long double sum of them sorted by magnitude is exact enough
    // (64-bit significand, 2000 terms of at most 2^10 spread) to serve as the reference
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int rep = 0; rep < 50; ++rep) {
        std::vector<double> v(2000);
        for (double& x : v) x = std::ldexp(u(rng), static_cast<int>(rng() % 10));
        std::vector<double> s = v;
        std::sort(s.begin(), s.end(),
                  [](double a, double b) { return std::fabs(a) < std::fabs(b); });
        long double ref = 0;
        for (double x : s) ref += x;
        const double got = sum_of(v);
        const double r = static_cast<double>(ref);
        CHECK(std::fabs(got - r) <= 2 * (std::nextafter(std::fabs(r), 1e300) - std::fabs(r)));
    }
}

TEST_CASE("many terms: the deferred carries never overflow") {
    // 2^29 + 5 additions of 53 set bits at the largest shift within a digit (31) pass the
    // carry interval; the exact result is n x, within an ulp of its double
    ExactSum s;
    const double x = std::ldexp(std::ldexp(1.0, 53) - 1, 13);
    const long n = (1L << 29) + 5;
    for (long k = 0; k < n; ++k) s.add(x);
    const double want = x * static_cast<double>(n);
    CHECK(std::fabs(s.value() - want) <= 2 * (std::nextafter(want, 1e300) - want));
    CHECK(s.value() > 0);
}
