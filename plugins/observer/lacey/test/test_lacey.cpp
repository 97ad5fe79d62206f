// The Lacey index with known answers (segregated, random, hand-computed, bin masses,
// permutations; monodisperse and polydisperse), and the observer in situ with its fit.
#include <doctest/doctest.h>
#include <gmix/io/result_sink.hpp>
#include <gmix/testing/harness.hpp>

#include "lacey_index.hpp"

#include "psd.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

using namespace gmix;
using namespace gmix::lacey;

TEST_CASE("(a) perfectly segregated labels give M_seg = -n/((S-1)(n-1)); the S variant gives 0") {
    const std::size_t N = 10000;
    std::vector<Real> z(N), m(N, 1.0);
    std::vector<int> red(N);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<Real> u(0, 1);
    for (auto& x : z) x = u(rng);
    std::vector<Real> sorted = z;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < N; ++i) red[i] = z[i] < sorted[N / 2];
    const Result r = axial(z, m, red, 10, Denominator::s_minus_1);
    const Real n = 1000.0;
    CHECK(r.M == doctest::Approx(-n / (9 * (n - 1))).epsilon(1e-12));
    CHECK(axial(z, m, red, 10, Denominator::s).M == doctest::Approx(0.0).epsilon(1e-12).scale(1));
    CHECK(std::fabs(axial(z, m, red, 10, Denominator::s).M) < 1e-12);
}

TEST_CASE("(b) random labels: E[M] = 1 with S-1, 1 + 1/(S(n-1)) with S, axial S = 10 and "
          "cross-section S = 100") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<Real> u(0, 1);
    std::bernoulli_distribution coin(0.5);
    const std::size_t N = 4000;
    std::vector<Real> x(N), y(N), z(N), m(N, 1.0);
    for (std::size_t i = 0; i < N; ++i) {
        x[i] = u(rng);
        y[i] = u(rng);
        z[i] = u(rng);
    }
    for (int mode = 0; mode < 2; ++mode) {
        const int S = mode == 0 ? 10 : 100;
        const Real n = static_cast<Real>(N) / S;
        std::vector<Real> a1, a2;
        for (int d = 0; d < 400; ++d) {
            std::vector<int> red(N);
            for (auto& r : red) r = coin(rng);
            if (mode == 0) {
                a1.push_back(axial(z, m, red, S, Denominator::s_minus_1).M);
                a2.push_back(axial(z, m, red, S, Denominator::s).M);
            } else {
                a1.push_back(cross_section(x, y, m, red, 10, 10, Denominator::s_minus_1).M);
                a2.push_back(cross_section(x, y, m, red, 10, 10, Denominator::s).M);
            }
        }
        auto mean_sd = [](const std::vector<Real>& v) {
            Real mu = 0, s = 0;
            for (Real a : v) mu += a;
            mu /= static_cast<Real>(v.size());
            for (Real a : v) s += (a - mu) * (a - mu);
            return std::pair<Real, Real>{mu, std::sqrt(s / static_cast<Real>(v.size() - 1))};
        };
        // plain variables, not structured bindings: INFO captures them in a lambda
        const auto r1 = mean_sd(a1), r2 = mean_sd(a2);
        const Real m1 = r1.first, s1 = r1.second, m2 = r2.first, s2 = r2.second;
        INFO("S = " << S << ": mean M (S-1) " << m1 << " +- " << s1 / 20 << ", (S) " << m2);
        CHECK(std::fabs(m1 - 1.0) < 3 * s1 / 20);
        CHECK(std::fabs(m2 - (1.0 + 1.0 / (S * (n - 1)))) < 3 * s2 / 20);
    }
}

TEST_CASE("(b2) random labels on the HSBR size distribution: E[M] = 1 with the effective "
          "count, axial and cross-section; the count form reads low; monodisperse unchanged") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<Real> u(0, 1);
    std::bernoulli_distribution coin(0.5);
    // the HSBR PSD (d10 ... d90 of the powder) at size scale 5, full tails
    const Psd psd =
        Psd::from_table({506.0e-6, 712.7e-6, 904.6e-6, 1123.0e-6, 1345.0e-6},
                        {0.10, 0.25, 0.50, 0.75, 0.90}, 5, "linear", "point_mass", "exact");
    const std::size_t N = 6000;
    const std::vector<Real> d = psd.sample(N, rng);
    std::vector<Real> x(N), y(N), z(N), m(N), m1(N, 1.0);
    Real s1 = 0, s2 = 0;
    for (std::size_t i = 0; i < N; ++i) {
        x[i] = u(rng);
        y[i] = u(rng);
        z[i] = u(rng);
        m[i] = d[i] * d[i] * d[i];
        s1 += m[i];
        s2 += m[i] * m[i];
    }
    MESSAGE("HSBR PSD: effective count (sum m)^2 / sum m^2 = " << s1 * s1 / s2 / N << " n");
    const Variance eff{Denominator::s_minus_1, RandomVariance::effective_count};
    const Variance cnt{Denominator::s_minus_1, RandomVariance::count};
    for (int mode = 0; mode < 2; ++mode) {
        std::vector<Real> a_eff, a_cnt;
        for (int draw = 0; draw < 400; ++draw) {
            std::vector<int> red(N);
            for (auto& r : red) r = coin(rng);
            if (mode == 0) {
                a_eff.push_back(axial(z, m, red, 10, eff).M);
                a_cnt.push_back(axial(z, m, red, 10, cnt).M);
                // monodisperse: the two forms agree (equal counts per bin)
                CHECK(axial(z, m1, red, 10, eff).M ==
                      doctest::Approx(axial(z, m1, red, 10, cnt).M).epsilon(1e-12));
            } else {
                a_eff.push_back(cross_section(x, y, m, red, 10, 10, eff).M);
                a_cnt.push_back(cross_section(x, y, m, red, 10, 10, cnt).M);
                CHECK(cross_section(x, y, m1, red, 10, 10, eff).M ==
                      doctest::Approx(cross_section(x, y, m1, red, 10, 10, cnt).M).epsilon(1e-12));
            }
        }
        auto mean_se = [](const std::vector<Real>& v) {
            Real mu = 0, s = 0;
            for (Real a : v) mu += a;
            mu /= static_cast<Real>(v.size());
            for (Real a : v) s += (a - mu) * (a - mu);
            return std::pair<Real, Real>{
                mu, std::sqrt(s / static_cast<Real>(v.size() - 1) / static_cast<Real>(v.size()))};
        };
        const auto [me, se] = mean_se(a_eff);
        const auto [mc, sc] = mean_se(a_cnt);
        MESSAGE(std::string(mode == 0 ? "axial S = 10" : "cross-section S = 100")
                << ": mean M effective_count " << me << " +- " << se << ", count " << mc << " +- "
                << sc);
        CHECK(std::fabs(me - 1.0) < 3 * se);
        CHECK(mc < 1.0 - 3 * sc); // the monodisperse form is biased low for this PSD
    }
}

TEST_CASE("(c) a hand-computed 3-bin case") {
    // 9 equal particles, bins {1,2,3} {4,5,6} {7,8,9}, red {1,2,4}: f_b = 2/3, 1/3, 0, f = 1/3,
    // sigma^2 = 1/9, sigma0^2 = 2/9, n = 3, sigma_r^2 = 2/27  ->  M = (1/9 - 2/9)/(2/27 - 2/9) =
    // 3/4
    std::vector<Real> z{5, 1, 9, 2, 7, 4, 3, 8, 6}, m(9, 2.0);
    std::vector<int> red(9, 0);
    for (std::size_t i = 0; i < 9; ++i) red[i] = (z[i] == 1 || z[i] == 2 || z[i] == 4);
    const Result r = axial(z, m, red, 3, Denominator::s_minus_1);
    CHECK(r.M == doctest::Approx(0.75).epsilon(1e-12));
    CHECK(r.sigma2 == doctest::Approx(1.0 / 9).epsilon(1e-12));
    CHECK(r.f == doctest::Approx(1.0 / 3).epsilon(1e-12));
    CHECK(r.n_mean == 3);
    CHECK(r.s_eff == 3);
}

TEST_CASE("(d) equal-mass bins hold equal mass within one particle mass, polydisperse") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<Real> u(0, 1), ur(0.5e-3, 2.5e-3);
    const std::size_t N = 5000;
    std::vector<Real> x(N), y(N), m(N);
    Real mmax = 0, mt = 0;
    for (std::size_t i = 0; i < N; ++i) {
        x[i] = u(rng);
        y[i] = u(rng);
        const Real r = ur(rng);
        m[i] = r * r * r;
        mmax = std::max(mmax, m[i]);
        mt += m[i];
    }
    std::vector<int> bin(N);
    std::vector<std::size_t> idx(N);
    std::iota(idx.begin(), idx.end(), 0);
    equal_mass_bins(x, m, idx, 10, bin);
    std::vector<Real> mb(10, 0);
    for (std::size_t i = 0; i < N; ++i) mb[static_cast<std::size_t>(bin[i])] += m[i];
    for (Real b : mb) CHECK(std::fabs(b - mt / 10) <= mmax);
    std::vector<int> cells;
    std::vector<int> red(N, 0);
    cross_section(x, y, m, red, 10, 10, Denominator::s_minus_1, &cells);
    std::vector<Real> mc(100, 0);
    for (std::size_t i = 0; i < N; ++i) mc[static_cast<std::size_t>(cells[i])] += m[i];
    for (Real c : mc) CHECK(std::fabs(c - mt / 100) <= 2 * mmax);
}

TEST_CASE("(e) permuting the particles leaves M unchanged; empty bins are dropped") {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<Real> u(0, 1);
    const std::size_t N = 2000;
    std::vector<Real> z(N), m(N);
    std::vector<int> red(N);
    for (std::size_t i = 0; i < N; ++i) {
        z[i] = u(rng);
        m[i] = 0.5 + u(rng);
        red[i] = z[i] + 0.3 * u(rng) < 0.6;
    }
    const Real M0 = axial(z, m, red, 10, Denominator::s_minus_1).M;
    std::vector<std::size_t> perm(N);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Real> z2(N), m2(N);
    std::vector<int> r2(N);
    for (std::size_t i = 0; i < N; ++i) {
        z2[i] = z[perm[i]];
        m2[i] = m[perm[i]];
        r2[i] = red[perm[i]];
    }
    CHECK(axial(z2, m2, r2, 10, Denominator::s_minus_1).M == doctest::Approx(M0).epsilon(1e-12));
    // fewer particles than bins: S_eff < S; one particle: NaN
    const Result few = axial({0.1, 0.2, 0.3}, {1, 1, 1}, {1, 0, 0}, 10, Denominator::s_minus_1);
    CHECK(few.s_eff == 3);
    CHECK(std::isnan(axial({0.1}, {1}, {1}, 10, Denominator::s_minus_1).M));
}

TEST_CASE("bin counts are bounded: a cross-section of 65536^2 cells is refused at build") {
    auto build = [](const std::string& lacey) {
        testing::Harness h("time: {dt: 1.0e-5, steps: 1}\nspecies: [{name: red, density: "
                           "2500}]\nparticles:\n  - {species: red, count: 10, radius: 0.8e-3, "
                           "region: {min: [0, 0, 0], max: [0.02, 0.02, 0.02]}}\ncontact: {model: "
                           "linear_spring_dashpot, kn: 2000}\nobservers:\n  - " +
                           lacey + "\n");
    };
    std::string msg;
    try {
        build("{model: lacey, mode: cross_section, bins: 65536, red_species: red}");
    } catch (const ConfigError& e) {
        msg = e.what();
    }
    CHECK(msg.find("'bins'") != std::string::npos);
    CHECK(msg.find("at most 1000 bins per direction") != std::string::npos);
    msg.clear();
    try {
        build("{model: lacey, mode: axial, bins: 1000000000, red_species: red}");
    } catch (const ConfigError& e) {
        msg = e.what();
    }
    CHECK(msg.find("'bins'") != std::string::npos);
    CHECK_NOTHROW(build("{model: lacey, mode: cross_section, bins: 1000, red_species: red}"));
}

TEST_CASE("in situ: both modes and the fit on a mixing granular gas, stored in results.h5") {
    const std::string out = (std::filesystem::temp_directory_path() / "gmix_lacey_test").string();
    std::filesystem::remove_all(out);
    testing::Harness h(R"(
time: {dt: 1.0e-5, end: 0.4}
gravity: [0, 0, 0]
species: [{name: red, density: 2500}, {name: blue, density: 2500}]
particles:
  - {species: red, count: 250, radius: 0.8e-3, velocity_spread: 1.0, region: {min: [0, 0, 0], max: [0.01, 0.02, 0.02]}}
  - {species: blue, count: 250, radius: 0.8e-3, velocity_spread: 1.0, region: {min: [0.01, 0, 0], max: [0.02, 0.02, 0.02]}}
contact: {model: linear_spring_dashpot, kn: 2000, restitution: 1.0, mu_s: 0}
geometry: [{model: box, min: [0, 0, 0], max: [0.02, 0.02, 0.02]}]
observers:
  - {model: lacey, name: ax, mode: axial, axis: x, red_species: red, interval: 0.005}
  - {model: lacey, name: xs, mode: cross_section, axis: z, bins: 4, red_species: red, interval: 0.005, bin_mode: frozen}
)",
                       {}, {}, true, out);
    h.scene->run();
    const std::string f = out + "/results.h5";
    const auto M = read_dataset(f, "/observers/ax/M");
    REQUIRE(M.size() == 81);
    CHECK(M.front() < -0.05); // segregated start (about -1/9 - ...)
    CHECK(M.back() > 0.8);    // mixed at the end
    CHECK(read_attr_string(f, "/observers/ax/fit", "status") == "converged");
    const Real tm = read_attr_real(f, "/observers/ax/fit", "tm");
    const Real stm = read_attr_real(f, "/observers/ax/fit", "sigma_tm");
    CHECK(tm > 0.01);
    CHECK(tm < 0.3);
    CHECK(stm > 0);
    CHECK(stm < 0.2 * tm);
    CHECK(read_attr_string(f, "/observers/ax", "denominator") == "S-1");
    CHECK(read_attr_real(f, "/observers/xs", "bins") == 16);
    CHECK(read_attr_string(f, "/observers/xs", "bin_mode") == "frozen");
    const auto Mx = read_dataset(f, "/observers/xs/M");
    CHECK(Mx.size() == 81);
    CHECK(Mx.back() > Mx.front());
    std::filesystem::remove_all(out);
}

TEST_CASE("labels_bitwise: mixing_labels' columns give the Lacey observers' own labels, bitwise") {
    const auto tmp = std::filesystem::temp_directory_path();
    const std::string scene = R"(
time: {dt: 1.0e-5, end: 0.3}
gravity: [0, 0, 0]
species: [{name: pp, density: 2500}]
particles:
  - {species: pp, count: 500, radius: {uniform: [0.7e-3, 0.9e-3]}, velocity_spread: 0.5, region: {min: [0, 0, 0], max: [0.02, 0.02, 0.02]}}
contact: {model: linear_spring_dashpot, kn: 1000, restitution: 1.0, mu_s: 0}
geometry: [{model: box, min: [0, 0, 0], max: [0.02, 0.02, 0.02]}]
observers:
)";
    const std::string own = R"(
  - {model: lacey, name: ax, mode: axial, axis: x, label_source: axial_split, split_range: [0, 0.02], t_label: 0.1, interval: 0.005}
  - {model: lacey, name: rad, mode: cross_section, axis: x, bins: 4, label_source: radial_split, t_label: 0.1, interval: 0.005}
)";
    const std::string shared = R"(
  - {model: lacey, name: ax, mode: axial, axis: x, label_source: column, label_column: label_axial, interval: 0.005}
  - {model: lacey, name: rad, mode: cross_section, axis: x, bins: 4, label_source: column, label_column: label_radial, interval: 0.005}
  - {model: mixing_labels, name: labels, time: 0.1, axis: x, split_range: [0, 0.02], interval: 0.005}
)";
    auto run = [&](const std::string& obs, const std::string& name) {
        const std::string out = (tmp / name).string();
        std::filesystem::remove_all(out);
        testing::Harness h(scene + obs, {}, {}, true, out);
        h.scene->run();
        return out + "/results.h5";
    };
    const std::string a = run(own, "gmix_labels_own"), b = run(shared, "gmix_labels_shared");
    for (const char* g : {"/observers/ax", "/observers/rad"}) {
        const auto Ma = read_dataset(a, std::string(g) + "/M");
        const auto Mb = read_dataset(b, std::string(g) + "/M");
        REQUIRE(Ma.size() == 41);                      // t' = 0, 0.005, ..., 0.2
        CHECK(Ma == Mb);                               // bitwise
        CHECK(read_attr_real(b, g, "t_label") == 0.1); // the labeller's time
        CHECK(read_attr_real(a, g, "label_red_mass_fraction") ==
              read_attr_real(b, g, "label_red_mass_fraction"));
    }
    // the labeller is listed last, but sampled first: the labels exist at the Lacey observers'
    // first sample
    CHECK(read_attr_real(b, "/observers/labels", "labelled_at") ==
          read_dataset(a, "/observers/ax/t").front() + 0.1);
    CHECK(read_attr_real(b, "/observers/labels", "axial_split") ==
          read_attr_real(a, "/observers/ax", "label_split"));
    CHECK(read_attr_real(b, "/observers/labels", "radial_split") ==
          read_attr_real(a, "/observers/rad", "label_split"));
    const auto M = read_dataset(a, "/observers/ax/M");
    CHECK(M.front() < 0); // labelled segregated, then mixing
    CHECK(M.back() > M.front() + 0.1);
}

TEST_CASE("particles created after the labelling (label -1) are left out of the Lacey sample") {
    // 400 particles labelled at t = 0.1 s, 100 more inserted at 0.15 s: the last sample (the
    // final state) must equal the index of the labelled particles alone, in id order, bitwise
    const std::string out = (std::filesystem::temp_directory_path() / "gmix_lacey_late").string();
    std::filesystem::remove_all(out);
    testing::Harness h(R"(
time: {dt: 1.0e-5, end: 0.25}
gravity: [0, 0, 0]
species: [{name: pp, density: 2500}]
particles:
  - {species: pp, count: 400, radius: {uniform: [0.5e-3, 0.7e-3]}, velocity_spread: 0.5, region: {min: [0, 0, 0], max: [0.02, 0.02, 0.02]}}
  - {species: pp, count: 100, radius: 0.5e-3, velocity_spread: 0.5, region: {min: [0, 0, 0], max: [0.02, 0.02, 0.02]}, insert: {start: 0.15}}
contact: {model: linear_spring_dashpot, kn: 1000, restitution: 1.0, mu_s: 0}
geometry: [{model: box, min: [0, 0, 0], max: [0.02, 0.02, 0.02]}]
observers:
  - {model: mixing_labels, name: labels, time: 0.1, axis: x, split_range: [0, 0.02], interval: 0.005}
  - {model: lacey, name: ax, mode: axial, axis: x, label_source: column, label_column: label_axial, interval: 0.005}
)",
                       {}, {}, true, out);
    h.scene->run();
    const ParticleStore& P = h.particles();
    REQUIRE(P.size() == 500);
    const ExtraColumn* c = P.column("label_axial");
    REQUIRE(c != nullptr);
    std::vector<std::size_t> order(P.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return P.id[a] < P.id[b]; });
    std::vector<Real> x, m;
    std::vector<int> red;
    std::size_t late = 0;
    for (const auto k : order) {
        if (c->integer[k] < 0) {
            ++late;
            continue;
        }
        x.push_back(P.x[k][0]);
        m.push_back(P.mass[k]);
        red.push_back(c->integer[k] > 0);
    }
    CHECK(late == 100);
    const auto M = read_dataset(out + "/results.h5", "/observers/ax/M");
    REQUIRE(M.size() == 31); // t' = 0, 0.005, ..., 0.15
    CHECK(M.back() == axial(x, m, red, 10, Denominator::s_minus_1).M);
    std::filesystem::remove_all(out);
}
