// gmix::fit: the mixing-time fit recovers known parameters, its one-sigma errors are honest,
// and degenerate inputs give a status. (No Ceres header here: glog's CHECK would replace
// doctest's.)
#include <doctest/doctest.h>
#include <gmix/fit/fit.hpp>

#include <cmath>
#include <random>

using namespace gmix;
using namespace gmix::fit;

namespace {
std::vector<Real> grid(Real a, Real b, std::size_t n) {
    std::vector<Real> t(n);
    for (std::size_t k = 0; k < n; ++k)
        t[k] = a + (b - a) * static_cast<Real>(k) / static_cast<Real>(n - 1);
    return t;
}
std::vector<Real> curve(const std::vector<Real>& t, Real tm, Real t0) {
    std::vector<Real> m;
    for (Real x : t) m.push_back(1 - std::exp(-(x - t0) / tm));
    return m;
}
} // namespace

TEST_CASE("noiseless data: exact recovery and s^2 = 0") {
    const auto t = grid(0, 300, 301);
    const auto m = curve(t, 30.0, 5.0);
    const MixingFit f = fit_mixing(t, m);
    REQUIRE(f.status == Status::converged);
    CHECK(f.tm == doctest::Approx(30.0).epsilon(1e-8));
    CHECK(f.t0 == doctest::Approx(5.0).epsilon(1e-8));
    CHECK(f.s2 < 1e-20);
    CHECK(f.r2 == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(f.t99 == doctest::Approx(5.0 + 30.0 * std::log(100.0)).epsilon(1e-8));
    CHECK(f.n == 301);
}

TEST_CASE("Nelder-Mead (the paper's method) and Levenberg-Marquardt agree to 1e-6") {
    std::mt19937_64 rng(1);
    std::normal_distribution<Real> noise(0, 0.02);
    const auto t = grid(0, 300, 300);
    auto m = curve(t, 40.0, -3.0);
    for (auto& x : m) x += noise(rng);
    const MixingFit lm = fit_mixing(t, m);
    const MixingFit nm = fit_mixing_nelder_mead(t, m, 30.0, 0.0);
    REQUIRE(lm.status == Status::converged);
    CHECK(nm.tm == doctest::Approx(lm.tm).epsilon(1e-6));
    CHECK(nm.t0 == doctest::Approx(lm.t0).epsilon(1e-6));
}

TEST_CASE(
    "honest error bars: over 200 noisy series the 1-sigma interval covers the true tm 68% +- 7%") {
    std::mt19937_64 rng(2024);
    std::normal_distribution<Real> noise(0, 0.02);
    const Real tm = 50.0, t0 = 4.0;
    const auto t = grid(0, 300, 300);
    const auto clean = curve(t, tm, t0);
    int in1 = 0, in2 = 0, in1_t0 = 0;
    const int trials = 200;
    for (int k = 0; k < trials; ++k) {
        auto m = clean;
        for (auto& x : m) x += noise(rng);
        const MixingFit f = fit_mixing(t, m);
        REQUIRE(f.status == Status::converged);
        REQUIRE(std::isfinite(f.sigma_tm));
        in1 += std::fabs(f.tm - tm) <= f.sigma_tm;
        in2 += std::fabs(f.tm - tm) <= 2 * f.sigma_tm;
        in1_t0 += std::fabs(f.t0 - t0) <= f.sigma_t0;
        CHECK(f.rho >= -1.0);
        CHECK(f.rho <= 1.0);
    }
    const Real c1 = static_cast<Real>(in1) / trials, c2 = static_cast<Real>(in2) / trials;
    const Real c1t0 = static_cast<Real>(in1_t0) / trials;
    MESSAGE("coverage of tm: 1 sigma " << c1 << ", 2 sigma " << c2 << "; of t0: 1 sigma " << c1t0);
    CHECK(std::fabs(c1 - 0.68) <= 0.07);
    CHECK(std::fabs(c2 - 0.95) <= 0.04);
    CHECK(std::fabs(c1t0 - 0.68) <= 0.07);
}

TEST_CASE("degenerate inputs give a status, not a crash") {
    const auto t = grid(0, 100, 101);
    std::mt19937_64 rng(5);
    std::normal_distribution<Real> noise(0, 0.01);
    std::vector<Real> flat(t.size());
    for (auto& x : flat) x = 0.02 + noise(rng);
    CHECK(fit_mixing(t, flat).status == Status::not_rising);
    CHECK(fit_mixing({1.0}, {0.5}).status == Status::too_few_points);
    CHECK(fit_mixing({}, {}).status == Status::too_few_points);
    std::vector<Real> done(t.size(), 1.0);
    for (auto& x : done) x += 0.001 * noise(rng) + 0.001;
    CHECK(fit_mixing(t, done).status == Status::plateau_only);
    std::vector<Real> nan(t.size(), NAN);
    CHECK(fit_mixing(t, nan).status == Status::too_few_points);
    // a few NaN samples (e.g. S_eff < 2) are dropped and counted
    auto m = curve(t, 20.0, 0.0);
    m[3] = NAN;
    m[50] = INFINITY;
    const MixingFit f = fit_mixing(t, m);
    CHECK(f.status == Status::converged);
    CHECK(f.dropped == 2);
    CHECK(f.tm == doctest::Approx(20.0).epsilon(1e-8));
    // decreasing data
    std::vector<Real> down(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) down[k] = 0.9 - 0.5 * t[k] / 100;
    CHECK(fit_mixing(t, down).status == Status::not_rising);
    for (Status s : {Status::converged, Status::not_rising, Status::plateau_only,
                     Status::too_few_points, Status::failed})
        CHECK(std::string(status_name(s)).size() > 3);
}

TEST_CASE("fit window options and the threshold crossing") {
    const auto t = grid(0, 300, 301);
    const auto m = curve(t, 30.0, 5.0);
    MixingFitOptions o;
    o.fit_end_factor = 1.5;
    const MixingFit f = fit_mixing(t, m, o);
    const Real t99 = 5.0 + 30.0 * std::log(100.0);
    CHECK(f.t_end <= 1.5 * t99 + 1);
    CHECK(f.t_end >= 1.5 * t99 - 1);
    CHECK(f.tm == doctest::Approx(30.0).epsilon(1e-8));
    CHECK(first_crossing(t, m, 0.99) == doctest::Approx(t99).epsilon(1e-3));
    CHECK(first_crossing({0, 1, 2}, {0.0, 0.5, 1.0}, 0.75) == doctest::Approx(1.5));
    CHECK(std::isnan(first_crossing({0, 1}, {0.1, 0.2}, 0.99)));
    o = {};
    o.fit_start_m = 0.2;
    CHECK(fit_mixing(t, m, o).t_start >= 11.0);
}

TEST_CASE("power-law and one-parameter fits") {
    std::vector<Real> x, y;
    for (int k = 1; k <= 50; ++k) {
        x.push_back(k);
        y.push_back(3.0 * std::pow(k, 1.5));
    }
    const PowerLawFit p = fit_power_law(x, y);
    REQUIRE(p.status == Status::converged);
    CHECK(p.alpha == doctest::Approx(1.5).epsilon(1e-12));
    CHECK(std::exp(p.log_a) == doctest::Approx(3.0).epsilon(1e-10));
    CHECK(p.sigma_alpha < 1e-10);
    CHECK(fit_power_law({1.0}, {1.0}).status == Status::too_few_points);
    // y = exp(-p x)
    std::vector<Real> xs, ys;
    for (int k = 0; k < 100; ++k) {
        xs.push_back(0.1 * k);
        ys.push_back(std::exp(-0.7 * 0.1 * k));
    }
    auto f = [](Real xx, Real pp) { return std::exp(-pp * xx); };
    auto df = [](Real xx, Real pp) { return -xx * std::exp(-pp * xx); };
    const OneParameterFit o = fit_one_parameter(f, df, xs, ys, 0.2, 0.0);
    REQUIRE(o.status == Status::converged);
    CHECK(o.p == doctest::Approx(0.7).epsilon(1e-8));
}
