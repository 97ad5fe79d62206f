// Circulation and transport analysis with known answers (
// the tests listed there), on synthetic trajectories and fields.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <gmix/fit/diffusion.hpp>
#include <gmix/fit/fit.hpp>

#include "transport.hpp"

#include <cmath>
#include <numbers>
#include <random>

using namespace gmix;
using namespace gmix::transport;
constexpr Real pi = std::numbers::pi;

namespace {
/// Cycles of particles on circles: angle(t) per particle, sampled every dt over [0, T_end].
template <class Angle>
std::vector<Cycle> run_circles(int particles, Real dt, Real t_end, Angle&& angle, int sign = 1,
                               Real t_start = 0, Real r = 0.04, CycleDetector* out = nullptr) {
    CycleDetector det;
    det.sign = sign;
    det.t_start = t_start;
    det.r_min = 0.005;
    std::vector<CycleState> st(static_cast<std::size_t>(particles));
    std::vector<Cycle> cycles;
    const auto n = static_cast<long>(std::floor(t_end / dt + 1e-9));
    for (long k = 0; k <= n; ++k) {
        const Real t = k * dt;
        for (int i = 0; i < particles; ++i) {
            const Real a = angle(i, t, k);
            det.add(st[static_cast<std::size_t>(i)], i, t, r * std::cos(a), r * std::sin(a), 0,
                    cycles);
        }
    }
    if (out) *out = det;
    return cycles;
}
} // namespace

TEST_CASE("cycle time (a): uniform circle, T = 1.5 s, sampled at T/100, T/7, T/3.3 over 60 s") {
    const Real T = 1.5;
    for (Real div : {100.0, 7.0, 3.3}) {
        const auto c =
            run_circles(1, T / div, 60, [&](int, Real t, long) { return 0.3 + 2 * pi * t / T; });
        const CycleStats s = cycle_stats(c);
        INFO("sampling T/" << div);
        CHECK(s.cycles >= 38);
        CHECK(std::fabs(s.mean - T) / T < 1e-3);
    }
}

TEST_CASE("cycle time (b): random angular jitter of +-0.3 rad per sample keeps the mean") {
    const Real T = 1.5;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<Real> jit(-0.3, 0.3), ph(0, 2 * pi);
    std::vector<Real> phase(50);
    for (auto& p : phase) p = ph(rng);
    const auto c = run_circles(50, T / 100, 60, [&](int i, Real t, long) {
        return phase[static_cast<std::size_t>(i)] + 2 * pi * t / T + jit(rng);
    });
    const CycleStats s = cycle_stats(c);
    CHECK(s.particles_with_cycle == 50);
    CHECK(std::fabs(s.mean - T) / T < 1e-3);
}

TEST_CASE("cycle time (c, d): reverse rotation and oscillation across a boundary give no cycle") {
    CycleDetector det;
    auto rev = run_circles(
        3, 0.01, 30, [](int, Real t, long) { return -2 * pi * t / 1.5; }, 1, 0, 0.04, &det);
    CHECK(rev.empty());
    CHECK(det.backward > 60);
    // the same motion counts when the agitator turns clockwise
    CHECK(run_circles(
              3, 0.01, 30, [](int, Real t, long) { return -2 * pi * t / 1.5; }, -1)
              .size() >= 3 * 19);
    auto osc = run_circles(
        2, 0.01, 30,
        [](int, Real t, long) {
            return 0.5 * pi + 0.4 * std::sin(2 * pi * t / 0.7); // across the +y ray, back and forth
        },
        1, 0, 0.04, &det);
    CHECK(osc.empty());
    CHECK(det.forward > 40);
    CHECK(det.forward - det.backward <= 2);
}

TEST_CASE("cycle time (e): two periods give the count-weighted mean sum n_j T_j / sum n_j") {
    const Real T1 = 1.5, T2 = 4.0;
    const auto c = run_circles(
        2, 0.01, 60, [&](int i, Real t, long) { return 0.1 + 2 * pi * t / (i == 0 ? T1 : T2); });
    Real n1 = 0, n2 = 0;
    for (const auto& k : c) (k.id == 0 ? n1 : n2) += 1;
    CHECK(n1 >= 38);
    CHECK(n2 >= 13);
    const CycleStats s = cycle_stats(c);
    CHECK(s.mean == doctest::Approx((n1 * T1 + n2 * T2) / (n1 + n2)).epsilon(2e-3));
    CHECK(s.particles_with_cycle == 2);
}

TEST_CASE("cycle time (f): marks before t_start are ignored; points on the axis are skipped") {
    const Real T = 1.5;
    const auto c = run_circles(
        1, 0.01, 30, [&](int, Real t, long) { return 2 * pi * t / T; }, 1, 10.0);
    REQUIRE(!c.empty());
    CHECK(c.front().t_start >= 10.0);
    CHECK(c.front().t_start < 10.0 + T / 4 + 0.02);
    CHECK(cycle_stats(c).mean == doctest::Approx(T).epsilon(1e-3));
    // every 9th sample on the axis (skipped by r_min), a segment through the axis is flagged
    CycleDetector det;
    det.r_min = 0.005;
    CycleState s;
    std::vector<Cycle> cyc;
    for (long k = 0; k <= 3000; ++k) {
        const Real t = k * 0.01, a = 2 * pi * t / T;
        const bool axis = k % 9 == 4;
        det.add(s, 0, t, axis ? 0.0 : 0.04 * std::cos(a), axis ? 0.0 : 0.04 * std::sin(a), 0, cyc);
    }
    CHECK(cycle_stats(cyc).mean == doctest::Approx(T).epsilon(1e-3));
    CycleDetector d2;
    CycleState s2;
    std::vector<Cycle> c2;
    for (int k = 0; k < 100; ++k)
        d2.add(s2, 0, k * 0.1, k % 2 ? -0.04 : 0.04, k % 2 ? -0.01 : 0.01, 0, c2);
    CHECK(d2.flagged == 99);
    CHECK(c2.empty());
}

TEST_CASE("cycle dispersion: circle plus axial Brownian motion gives Dc = D T and D_SI = D") {
    const Real T = 1.5, D = 1e-5, dt = T / 200;
    const int P = 200;
    std::mt19937_64 rng(3);
    std::normal_distribution<Real> nd(0, std::sqrt(2 * D * dt));
    std::uniform_real_distribution<Real> ph(0, 2 * pi);
    for (int mode = 0; mode < 3; ++mode) { // Brownian, no axial motion, constant drift
        CycleDetector det;
        det.r_min = 0.005;
        std::vector<CycleState> st(P);
        std::vector<Real> z(P, 0.075), phase(P);
        for (auto& p : phase) p = ph(rng);
        std::vector<Cycle> cycles;
        for (long k = 0; k * dt <= 300; ++k) {
            const Real t = k * dt;
            for (int i = 0; i < P; ++i) {
                const Real a = phase[static_cast<std::size_t>(i)] + 2 * pi * t / T;
                if (k > 0)
                    z[static_cast<std::size_t>(i)] += mode == 0 ? nd(rng) : mode == 2 ? 1e-4 : 0;
                det.add(st[static_cast<std::size_t>(i)], i, t, 0.04 * std::cos(a),
                        0.04 * std::sin(a), z[static_cast<std::size_t>(i)], cycles);
            }
        }
        const CycleDispersion r = cycle_dispersion(cycles);
        REQUIRE(r.cycles > 190 * P);
        if (mode == 0) {
            INFO("Dc = " << r.Dc << " +- " << r.sigma_Dc);
            CHECK(std::fabs(r.Dc - D * T) < 3 * r.sigma_Dc);
            CHECK(std::fabs(r.D_si - D) < 3 * r.sigma_D_si);
            CHECK(r.sigma_Dc < 0.02 * D * T);
        } else {
            CHECK(r.Dc < 1e-20);
            if (mode == 2) CHECK(r.mean_dz == doctest::Approx(1e-4 * T / dt).epsilon(1e-6));
        }
    }
}

namespace {
struct CgCase {
    std::vector<Real> x, y, vx, vy, m;
};
Real cg_omega(const CgCase& c, Real* mass_field = nullptr, Real* omega_p = nullptr) {
    CgGrid g(50, 0.067, 0.85e-3, 0.15);
    g.begin_snapshot();
    ParticleOmega po;
    Real mass = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        g.add(c.x[i], c.y[i], c.m[i], c.m[i] / 900, c.vx[i], c.vy[i]);
        po.add(c.x[i], c.y[i], c.m[i], c.vx[i], c.vy[i]);
        mass += c.m[i];
    }
    if (mass_field) *mass_field = g.total_mass() / mass;
    if (omega_p) *omega_p = po.value();
    return g.mean_omega(0.01);
}
/// n particles uniform by area in the lower half (y < 0) of the annulus [r0, r1].
CgCase annulus(std::mt19937_64& rng, int n, Real r0, Real r1, Real omega, CgCase c = {}) {
    std::uniform_real_distribution<Real> u(0, 1), mm(0.5e-6, 2e-6);
    for (int i = 0; i < n; ++i) {
        const Real r = std::sqrt(r0 * r0 + u(rng) * (r1 * r1 - r0 * r0)), a = pi + pi * u(rng);
        const Real x = r * std::cos(a), y = r * std::sin(a);
        c.x.push_back(x);
        c.y.push_back(y);
        c.vx.push_back(-omega * y);
        c.vy.push_back(omega * x);
        c.m.push_back(mm(rng));
    }
    return c;
}
} // namespace

TEST_CASE("CG (a, d, e): rigid rotation T = 1.5 s returns its period, its mass and omega_p") {
    std::mt19937_64 rng(11);
    const Real T = 1.5, W = 2 * pi / T;
    const CgCase c = annulus(rng, 20000, 0.011, 0.066, W);
    Real mf = 0, wp = 0;
    const Real w = cg_omega(c, &mf, &wp);
    CHECK(std::fabs(2 * pi / w - T) / T < 1e-3);
    CHECK(std::fabs(mf - 1) < 0.02);
    CHECK(std::fabs(wp - w) / w < 0.01);
    CHECK(wp == doctest::Approx(W).epsilon(1e-12));
    // clockwise: the sign follows
    const CgCase cw = annulus(rng, 5000, 0.011, 0.066, -W);
    CHECK(cg_omega(cw) < 0);
}

TEST_CASE("CG (b, e): two concentric bands give the mass-weighted mean of their rates") {
    std::mt19937_64 rng(12);
    const Real W1 = 2 * pi / 1.5, W2 = 2 * pi / 4.0;
    CgCase c = annulus(rng, 10000, 0.011, 0.035, W1);
    const std::size_t n1 = c.x.size();
    c = annulus(rng, 10000, 0.040, 0.066, W2, c);
    Real m1 = 0, m2 = 0;
    for (std::size_t i = 0; i < c.m.size(); ++i) (i < n1 ? m1 : m2) += c.m[i];
    const Real expect = (m1 * W1 + m2 * W2) / (m1 + m2);
    Real wp = 0;
    const Real w = cg_omega(c, nullptr, &wp);
    CHECK(w == doctest::Approx(expect).epsilon(5e-3));
    CHECK(std::fabs(wp - w) / w < 0.01);
}

TEST_CASE("CG (c): uniform translation of a set symmetric about the axis gives omega = 0") {
    std::mt19937_64 rng(13);
    CgCase c = annulus(rng, 5000, 0.011, 0.066, 0);
    const std::size_t n = c.x.size();
    for (std::size_t i = 0; i < n; ++i) {
        c.x.push_back(-c.x[i]);
        c.y.push_back(-c.y[i]);
        c.m.push_back(c.m[i]);
    }
    c.vx.assign(2 * n, 0.07);
    c.vy.assign(2 * n, -0.03);
    Real wp = 1;
    CHECK(std::fabs(cg_omega(c, nullptr, &wp)) < 1e-12);
    CHECK(std::fabs(wp) < 1e-12);
}

namespace {
/// Particle-major tracks z[i * samples + k].
std::vector<float> walkers(std::size_t P, std::size_t S, Real D, Real dt, Real drift, bool reflect,
                           Real L, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<Real> nd(0, std::sqrt(2 * D * dt));
    std::uniform_real_distribution<Real> u(0, L);
    std::vector<float> z(P * S);
    for (std::size_t i = 0; i < P; ++i) {
        Real v = u(rng);
        for (std::size_t k = 0; k < S; ++k) {
            if (k > 0) {
                v += nd(rng);
                if (reflect) {
                    if (v < 0) v = -v;
                    if (v > L) v = 2 * L - v;
                }
            }
            z[i * S + k] = static_cast<float>(v + drift * dt * static_cast<Real>(k));
        }
    }
    return z;
}
} // namespace

TEST_CASE("Einstein (a, b): free Brownian walkers give D for every lag and alpha = 1; a drift "
          "changes nothing") {
    // 2000 walkers, 300 s, step 0.1 s (4000 at 0.02 s would take too long in CI)
    const std::size_t P = 2000, S = 3001;
    const Real D = 1e-5, dt = 0.1;
    const auto z = walkers(P, S, D, dt, 0, false, 0.15, 21);
    const auto zd = walkers(P, S, D, dt, 1e-3, false, 0.15, 21);
    std::vector<Real> x, y;
    std::size_t checked = 0;
    for (std::size_t lag : sweep_lags(S)) {
        const EinsteinPoint e = einstein(z, P, S, dt, lag, 1);
        INFO("dt = " << e.dt << " D = " << e.D << " +- " << e.sigma_D);
        CHECK(std::fabs(e.D - D) < 3 * e.sigma_D);
        const EinsteinPoint ed = einstein(zd, P, S, dt, lag, 1);
        CHECK(std::fabs(ed.D - e.D) < 2e-3 * e.D);
        CHECK(ed.mean_dz == doctest::Approx(1e-3 * e.dt + e.mean_dz).epsilon(1e-3));
        if (e.dt > 25 && e.dt < 100) {
            x.push_back(e.dt);
            y.push_back(e.msd);
        }
        ++checked;
    }
    CHECK(checked > 45);
    const fit::PowerLawFit a = fit::fit_power_law(x, y);
    CHECK(a.status == fit::Status::converged);
    CHECK(std::fabs(a.alpha - 1) < 0.03);
    // non-overlapping windows estimate the same D
    const EinsteinPoint no = einstein(z, P, S, dt, 500, 500);
    CHECK(no.windows == 6);
    CHECK(std::fabs(no.D - D) < 3 * no.sigma_D);
}

TEST_CASE("Einstein (c): reflecting walkers in [0, L] follow the bounded-diffusion MSD") {
    const std::size_t P = 4000, S = 6001;
    const Real D = 2e-5, dt = 0.1, L = 0.15;
    const auto z = walkers(P, S, D, dt, 0, true, L, 22);
    for (Real lag_s : {1.0, 3.0, 10.0, 30.0, 100.0}) {
        const EinsteinPoint e =
            einstein(z, P, S, dt, static_cast<std::size_t>(std::llround(lag_s / dt)), 1);
        const Real ref = fit::confined_msd(lag_s, D, L);
        INFO("dt = " << lag_s << " MSD = " << e.msd << " formula " << ref);
        CHECK(std::fabs(e.msd - ref) / ref < 0.02);
    }
    CHECK(fit::confined_msd(0, D, L) == doctest::Approx(0).scale(1e-3));
    CHECK(fit::confined_msd(1e6, D, L) == doctest::Approx(L * L / 6).epsilon(1e-12));
}

TEST_CASE("Einstein (e): the confined fit recovers D of reflected walkers in a 0.15 m bed where "
          "the fixed 50 s window is biased low") {
    const std::size_t P = 2000, S = 801; // 400 s at 0.5 s
    const Real dt = 0.5, L = 0.15;
    int seed = 31;
    for (Real D : {1e-5, 4e-5, 9e-5}) {
        const auto z = walkers(P, S, D, dt, 0, true, L, seed++);
        std::vector<Real> dts;
        std::vector<std::vector<double>> per;
        for (std::size_t lag : sweep_lags(S)) {
            per.emplace_back();
            dts.push_back(einstein(z, P, S, dt, lag, 1, &per.back()).dt);
        }
        const EinsteinPoint fixed = einstein(z, P, S, dt, 100, 1); // 50 s
        const ConfinedFit c = confined_fit(dts, per, L, 25, 100, fixed.D);
        const Real bias = fit::confined_msd(50, D, L) / (2 * D * 50);
        MESSAGE(fmt::format(
            "D = {:.0e}: confined fit {:.4e} +- {:.2e} ({:+.2f} SE, {} points); "
            "fixed 50 s window {:.4e} = {:.3f} D (bounded-diffusion formula {:.3f})",
            D, c.D, c.sigma_D, (c.D - D) / c.sigma_D, c.points, fixed.D, fixed.D / D, bias));
        CHECK(c.status != fit::Status::failed);
        CHECK(c.points > 5);
        CHECK(std::fabs(c.D - D) < 3 * c.sigma_D);
        CHECK(c.sigma_D < 0.1 * D);
        CHECK(fixed.D / D == doctest::Approx(bias).epsilon(0.03));
        CHECK(fixed.D < 0.85 * D); // the known bias of the fixed window
    }
}

TEST_CASE("Einstein (d): ballistic motion gives MSD = var(u) dt^2 and alpha = 2") {
    const std::size_t P = 500, S = 2001;
    const Real dt = 0.1;
    std::mt19937_64 rng(23);
    std::normal_distribution<Real> nu(0, 1e-4);
    std::vector<float> z(P * S);
    std::vector<Real> u(P);
    Real mu = 0;
    for (auto& v : u) mu += (v = nu(rng));
    mu /= P;
    Real var = 0;
    for (Real v : u) var += (v - mu) * (v - mu);
    var /= P;
    for (std::size_t i = 0; i < P; ++i)
        for (std::size_t k = 0; k < S; ++k)
            z[i * S + k] = static_cast<float>(0.075 + u[i] * dt * static_cast<Real>(k));
    std::vector<Real> x, y;
    for (std::size_t lag : sweep_lags(S)) {
        const EinsteinPoint e = einstein(z, P, S, dt, lag, 1);
        if (e.dt < 1) continue; // float resolution of tiny displacements
        CHECK(e.msd == doctest::Approx(var * e.dt * e.dt).epsilon(1e-3));
        if (e.dt > 25 && e.dt < 100) {
            x.push_back(e.dt);
            y.push_back(e.msd);
        }
    }
    CHECK(fit::fit_power_law(x, y).alpha == doctest::Approx(2).epsilon(1e-3));
}

TEST_CASE("diffusion model: initial value, symmetry, mass conservation, limits") {
    fit::DiffusionModel m;
    CHECK(fit::diffusion_lacey(m, 0, 1e-5) == doctest::Approx(-1.0 / 9).epsilon(1e-12));
    m.s_minus_1 = false;
    CHECK(std::fabs(fit::diffusion_lacey(m, 0, 1e-5)) < 1e-12);
    m.s_minus_1 = true;
    const Real L = 0.15, D = 1e-5;
    for (Real t : {1.0, 20.0, 200.0}) {
        for (Real z : {0.01, 0.05, 0.07}) {
            CHECK(fit::diffusion_concentration(L - z, t, D, L, L / 2) ==
                  doctest::Approx(1 - fit::diffusion_concentration(z, t, D, L, L / 2))
                      .epsilon(1e-11));
        }
        for (Real zs : {0.5 * L, 0.3 * L}) { // int_0^L c dz = z_s (midpoint rule)
            const int n = 20000;
            Real s = 0;
            for (int k = 0; k < n; ++k)
                s += fit::diffusion_concentration((k + 0.5) * L / n, t, D, L, zs) * L / n;
            CHECK(s == doctest::Approx(zs).epsilon(1e-6));
        }
    }
    CHECK(fit::diffusion_lacey(m, 1e5, D) == doctest::Approx(1).epsilon(1e-12));
    // truncation converged: a tighter tolerance changes nothing visible, more terms at early t
    int n1 = 0, n2 = 0;
    const Real c1 = fit::diffusion_concentration(0.07, 0.5, D, L, L / 2, 1e-12, &n1);
    const Real c2 = fit::diffusion_concentration(0.07, 0.5, D, L, L / 2, 1e-15, &n2);
    CHECK(std::fabs(c1 - c2) < 1e-11);
    CHECK(n2 > n1);
    int n3 = 0;
    fit::diffusion_concentration(0.07, 50, D, L, L / 2, 1e-12, &n3);
    CHECK(n3 < n1);
}

TEST_CASE("diffusion model: one term against the series, the late-time form, bin average") {
    fit::DiffusionModel m;
    const Real L = 0.15, D = 1e-5;
    auto at = [&](Real tau) { return tau * L * L / D; };
    const Real d22 =
        fit::diffusion_lacey(m, at(0.022), D) - fit::diffusion_lacey_late(m, at(0.022), D);
    const Real d44 =
        fit::diffusion_lacey(m, at(0.044), D) - fit::diffusion_lacey_late(m, at(0.044), D);
    INFO("differences " << d22 << " " << d44);
    CHECK(std::fabs(d22) == doctest::Approx(2e-3).epsilon(0.25));
    CHECK(std::fabs(d44) == doctest::Approx(4e-5).epsilon(0.25));
    for (Real tau : {0.05, 0.1, 0.3})
        CHECK(std::fabs(fit::diffusion_lacey(m, at(tau), D) -
                        fit::diffusion_lacey_late(m, at(tau), D)) < 1e-4);
    fit::DiffusionModel a = m;
    a.bin_average = true;
    Real prev = 1;
    for (Real tau : {0.01, 0.05, 0.2, 0.5}) {
        const Real diff =
            std::fabs(fit::diffusion_lacey(m, at(tau), D) - fit::diffusion_lacey(a, at(tau), D));
        CHECK(diff < prev);
        prev = diff;
    }
    CHECK(prev < 1e-4);
}

TEST_CASE("diffusion model: the fit recovers D from a noisy synthetic curve, with its error") {
    fit::DiffusionModel m;
    const Real D = 2e-5;
    std::mt19937_64 rng(31);
    std::normal_distribution<Real> noise(0, 0.01);
    std::vector<Real> t, M;
    for (Real s = 0; s <= 300; s += 1) {
        t.push_back(s);
        M.push_back(fit::diffusion_lacey(m, s, D) + noise(rng));
    }
    const fit::DiffusionFit f = fit::fit_diffusion(m, t, M);
    REQUIRE(f.status == fit::Status::converged);
    INFO("D = " << f.D << " +- " << f.sigma_D);
    CHECK(std::fabs(f.D - D) < 3 * f.sigma_D);
    CHECK(f.sigma_D < 0.05 * D);
    CHECK(f.rms == doctest::Approx(0.01).epsilon(0.15));
    // sigma_D by its formula: sqrt(s^2 / sum (dM/dD)^2), central differences
    Real sj = 0, ssr = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const Real h = 1e-3 * f.D;
        const Real d =
            (fit::diffusion_lacey(m, t[k], f.D + h) - fit::diffusion_lacey(m, t[k], f.D - h)) /
            (2 * h);
        sj += d * d;
        const Real r = M[k] - fit::diffusion_lacey(m, t[k], f.D);
        ssr += r * r;
    }
    const Real sigma_spec = std::sqrt(ssr / static_cast<Real>(t.size() - 1) / sj);
    CHECK(f.sigma_D == doctest::Approx(sigma_spec).epsilon(0.01));
    // noiseless: exact recovery
    std::vector<Real> M0;
    for (Real s : t) M0.push_back(fit::diffusion_lacey(m, s, D));
    CHECK(fit::fit_diffusion(m, t, M0).D == doctest::Approx(D).epsilon(1e-6));
    // a flat curve has no D inside the range: not converged, with a message
    const fit::DiffusionFit flat = fit::fit_diffusion(m, t, std::vector<Real>(t.size(), 1.0));
    CHECK(flat.status != fit::Status::converged);
    CHECK(!flat.message.empty());
}

TEST_CASE("mixing-time fit of the diffusion-model curve: tm = 0.95 L^2/(2 pi^2 D) (spec 2)") {
    fit::DiffusionModel m;
    std::vector<Real> t, M;
    for (Real s = 0; s <= 600; s += 0.5) {
        t.push_back(s);
        M.push_back(fit::diffusion_lacey(m, s, 1e-5));
    }
    const fit::MixingFit f = fit::fit_mixing(t, M);
    REQUIRE(f.status == fit::Status::converged);
    CHECK(std::fabs(f.tm - 108.5) < 1.0);
}

TEST_CASE("predicted mixing time: t99 on the model curve, tm of its fit, both scale as L^2/D") {
    fit::DiffusionModel m; // L = 0.15 m, 10 bins, half red
    const Real D = 1e-5;
    const fit::DiffusionPrediction p = fit::predict_mixing(m, D);
    REQUIRE(p.status == fit::Status::converged);
    // t99 is where the model reaches 0.99
    CHECK(fit::diffusion_lacey(m, p.t99, D) == doctest::Approx(0.99).epsilon(1e-9));
    CHECK(fit::diffusion_lacey(m, 0.999 * p.t99, D) < 0.99);
    // the same fit on an independent, finer grid over [0, t99]: grid-converged to 0.2 %
    std::vector<Real> t, M;
    for (int k = 0; k <= 3000; ++k) {
        t.push_back(p.t99 * k / 3000.0);
        M.push_back(fit::diffusion_lacey(m, t.back(), D));
    }
    const fit::MixingFit f = fit::fit_mixing(t, M);
    CHECK(p.tm == doctest::Approx(f.tm).epsilon(2e-3));
    // near the one-mode time L^2 / (2 pi^2 D) = 114 s (0.95 of it over a long window)
    const Real tau = m.L * m.L / (2 * std::numbers::pi * std::numbers::pi * D);
    CHECK(p.tm > 0.85 * tau);
    CHECK(p.tm < 1.05 * tau);
    // the model depends on D t / L^2 only
    const fit::DiffusionPrediction q = fit::predict_mixing(m, 4 * D);
    CHECK(q.tm == doctest::Approx(p.tm / 4).epsilon(1e-6));
    CHECK(q.t99 == doctest::Approx(p.t99 / 4).epsilon(1e-9));
    fit::DiffusionModel m2 = m;
    m2.L = 0.3;
    CHECK(fit::predict_mixing(m2, D).tm == doctest::Approx(4 * p.tm).epsilon(1e-6));
    // no prediction without a positive D
    CHECK(fit::predict_mixing(m, 0).status == fit::Status::failed);
    CHECK(std::isnan(fit::predict_mixing(m, NAN).tm));
    MESSAGE(fmt::format("D = 1e-5 m^2/s, L = 0.15 m: tm = {:.2f} s, t99 = {:.1f} s, L^2/(2 pi^2 D) "
                        "= {:.1f} s",
                        p.tm, p.t99, tau));
}

#include <gmix/io/result_sink.hpp>
#include <gmix/testing/harness.hpp>

#include <filesystem>

TEST_CASE("in situ: all five observers on a prescribed rotating scene with known answers") {
    // rigid rotation with T = 1.5 s plus axial Brownian motion (D = 2e-4 m^2/s, reflected at
    // 0 and L): cycle time T, omega = 2 pi / T, MSD of bounded diffusion, diffusion-model D
    const std::string out = std::string(GMIX_TEST_BUILD_DIR) + "/transport_insitu"; // plotted too
    std::filesystem::remove_all(out);
    const Real T = 1.5, D = 2e-4, L = 0.15;
    testing::Harness h(R"(
time: {dt: 0.01, end: 20.0}
gravity: [0, 0, 0]
species: [{name: pp, density: 900}]
particles:
  - {species: pp, count: 1500, radius: 1.0e-3, region: {min: [-0.06, -0.06, 0.002], max: [0.06, 0.06, 0.148], cylinder_radius: 0.06}}
  - {species: pp, count: 500, radius: 1.1e-3, region: {min: [-0.06, -0.06, 0.002], max: [0.06, 0.06, 0.148], cylinder_radius: 0.06}}
integrator: {model: prescribed_motion, period: 1.5, D: 2.0e-4, seed: 5}
observers:
  - {model: lacey, name: lacey_axial, mode: axial, label_source: axial_split, t_label: 1.0, interval: 0.1}
  - {model: cycle_time, name: cycles, t_label: 1.0, direction: ccw, d_large: 2.1e-3}
  - {model: cycle_dispersion, name: cdisp, t_label: 1.0, direction: ccw, d_large: 2.1e-3}
  - {model: einstein_dispersion, name: einstein, t_label: 1.0, einstein_dt: 0.5, alpha_range: [0.1, 0.5], confined_fit: true, d_large: 2.1e-3}
  - {model: cg_angular_velocity, name: cg, t_label: 1.0, window: [0, 10], direction: ccw, d_large: 2.1e-3}
  - {model: diffusion_model, name: model, lacey: lacey_axial, dispersion: [einstein, cdisp], fit_end: 8.0}
)",
                       {GMIX_TEST_PRESCRIBED}, {}, true, out);
    h.scene->run();
    const std::string f = out + "/results.h5";
    // cycle time: the large class is the 500 particles of 2.2 mm diameter (nearly equal masses,
    // so that the Lacey noise floor is that of a monodisperse bed)
    CHECK(read_attr_real(f, "/observers/cycles", "particles_tracked") == 500);
    CHECK(read_attr_real(f, "/observers/cycles", "mean") == doctest::Approx(T).epsilon(2e-3));
    CHECK(read_attr_real(f, "/observers/cycles", "cycles") > 500 * 11);
    CHECK(read_attr_real(f, "/observers/cycles", "backward_crossings") == 0);
    CHECK(read_dataset(f, "/observers/cycles/cycles/duration").size() ==
          static_cast<std::size_t>(read_attr_real(f, "/observers/cycles", "cycles")));
    // cycle dispersion: bounded diffusion over one period
    const Real Dc = read_attr_real(f, "/observers/cdisp", "Dc");
    const Real sDc = read_attr_real(f, "/observers/cdisp", "sigma_Dc");
    const Real Dc_ref = fit::confined_msd(T, D, L) / 2;
    INFO("Dc = " << Dc << " +- " << sDc << ", bounded diffusion " << Dc_ref);
    CHECK(std::fabs(Dc - Dc_ref) < 3 * sDc + 0.01 * Dc_ref);
    // Einstein: MSD at 0.5 s against the bounded-diffusion formula; the confined fit finds D
    const Real De = read_attr_real(f, "/observers/einstein", "D_fixed_dt");
    const Real sDe = read_attr_real(f, "/observers/einstein", "sigma_D_fixed_dt");
    const Real De_ref = fit::confined_msd(0.5, D, L) / (2 * 0.5);
    INFO("D_einstein = " << De << " +- " << sDe << ", formula " << De_ref);
    CHECK(std::fabs(De - De_ref) < 3 * sDe);
    CHECK(read_attr_real(f, "/observers/einstein", "confined_D") ==
          doctest::Approx(D).epsilon(0.05));
    // the confined D is the one reported as D
    CHECK(read_attr_real(f, "/observers/einstein", "D") ==
          read_attr_real(f, "/observers/einstein", "confined_D"));
    // the exponent over 0.1-0.5 s is that of the bounded-diffusion formula (slightly below 1)
    std::vector<Real> xs, ys;
    for (const Real x : read_dataset(f, "/observers/einstein/sweep/dt"))
        if (x > 0.1 && x < 0.5) {
            xs.push_back(x);
            ys.push_back(fit::confined_msd(x, D, L));
        }
    const Real alpha_ref = fit::fit_power_law(xs, ys).alpha;
    CHECK(alpha_ref < 0.99);
    CHECK(read_attr_real(f, "/observers/einstein", "alpha") ==
          doctest::Approx(alpha_ref).epsilon(0.02));
    CHECK(read_dataset(f, "/observers/einstein/sweep/dt").size() > 40);
    // CG: the period of the rigid rotation, counter-clockwise
    CHECK(read_attr_real(f, "/observers/cg", "t_c") == doctest::Approx(T).epsilon(5e-3));
    CHECK(read_attr_string(f, "/observers/cg", "sign_check") == "ok");
    CHECK(read_attr_real(f, "/observers/cg", "t_c_p_large") == doctest::Approx(T).epsilon(1e-9));
    CHECK(read_attr_real(f, "/observers/cg", "mass_in_field") ==
          doctest::Approx(read_attr_real(f, "/observers/cg", "mass_mean")).epsilon(0.02));
    CHECK(read_attr_real(f, "/observers/cg", "snapshots") == 101);
    CHECK(read_dataset(f, "/observers/cg/omega").size() == 2500);
    // diffusion model: the Lacey curve of a reflected random walk is the diffusion solution
    const Real Dfit = read_attr_real(f, "/observers/model/fit", "D");
    const Real sDfit = read_attr_real(f, "/observers/model/fit", "sigma_D");
    INFO("D_fit = " << Dfit << " +- " << sDfit);
    // sigma_D is a lower bound (successive snapshots are correlated): over seeds 1-6 the fitted
    // D scatters by 5 % around 1.07 D (centre sampling), so the test allows 15 %
    CHECK(std::fabs(Dfit - D) < 0.15 * D);
    CHECK(sDfit > 0);
    CHECK(read_attr_real(f, "/observers/model/predictions/einstein", "rms") < 0.1);
    CHECK(read_dataset(f, "/observers/model/curves/M_fit").size() ==
          read_dataset(f, "/observers/lacey_axial/t").size());
}

TEST_CASE("diffusion_model listed before its lacey observer is refused before the run") {
    const std::string out =
        (std::filesystem::temp_directory_path() / "gmix_transport_order").string();
    std::filesystem::remove_all(out);
    bool threw = false;
    try {
        testing::Harness h(R"(
time: {dt: 0.01, end: 0.5}
gravity: [0, 0, 0]
species: [{name: pp, density: 900}]
particles:
  - {species: pp, count: 50, radius: 1.0e-3, region: {min: [-0.06, -0.06, 0.002], max: [0.06, 0.06, 0.148], cylinder_radius: 0.06}}
integrator: {model: prescribed_motion}
observers:
  - {model: diffusion_model, name: model, lacey: lacey_axial}
  - {model: lacey, name: lacey_axial, mode: axial, label_source: axial_split, interval: 0.1}
)",
                           {GMIX_TEST_PRESCRIBED}, {}, true, out);
        h.scene->run();
    } catch (const ConfigError& e) {
        threw = true;
        CHECK(std::string(e.what()).find("list diffusion_model after it") != std::string::npos);
    }
    CHECK(threw);
    CHECK(!std::filesystem::exists(out + "/results.h5"));
}
