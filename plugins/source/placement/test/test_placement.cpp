// The placement plugin's building blocks: the size distribution, the fill level of a horizontal
// cylinder, the data-file reader.
#include "data_file.hpp"
#include "placement.hpp"
#include "psd.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace gmix;

TEST_CASE("PSD: for 2e5 samples the volume-weighted CDF matches the table within 0.005 at all five "
          "points") {
    const std::vector<Real> d{506.0e-6, 712.7e-6, 904.6e-6, 1123.0e-6, 1345.0e-6},
        q{0.10, 0.25, 0.50, 0.75, 0.90};
    const Psd p = Psd::from_table(d, q, 3.0, "linear", "point_mass", "exact");
    std::mt19937_64 rng(5);
    const auto s = p.sample(200000, rng);
    Real vt = 0;
    for (Real x : s) vt += x * x * x;
    for (std::size_t k = 0; k < d.size(); ++k) {
        Real v = 0;
        for (Real x : s)
            if (x < 3.0 * d[k] * (1 - 1e-12))
                v += x * x * x; // below d_k (the point mass sits at d_90)
        INFO("d = " << d[k]);
        CHECK(std::fabs(v / vt - q[k]) < 0.005);
    }
    // number fractions expected for this table: lowest class 0.530, point mass 0.012
    CHECK(p.classes.front().p == doctest::Approx(0.530).epsilon(0.01));
    CHECK(p.classes.back().p == doctest::Approx(0.012).epsilon(0.05));
    CHECK(p.mean_diameter() == doctest::Approx(1.69e-3).epsilon(0.01));
    CHECK(p.d_min() == doctest::Approx(3 * 299.3e-6).epsilon(1e-3));
    // never below the lower bound
    for (Real x : s) CHECK(x >= p.d_min() * (1 - 1e-12));
    // particles per m^3 of solid: 2.343e8 at scale 3 (docs/hsbr.md)
    CHECK(1.0 / p.mean_volume() == doctest::Approx(2.343e8).epsilon(0.01));
    // discrete classes (the peer scene's kind)
    const Psd c = Psd::from_classes({1e-3, 2e-3}, {0.5, 0.5}, 1.0);
    CHECK(c.classes[0].p == doctest::Approx(8.0 / 9.0));
}

TEST_CASE("fill level of a horizontal cylinder: the segment below y_s holds the fraction f") {
    const Real R = 0.07;
    CHECK(cylinder_fill_level(0.5, R) == doctest::Approx(0.0).epsilon(1e-12).scale(R));
    CHECK(cylinder_fill_level(0.0, R) == doctest::Approx(-R));
    CHECK(cylinder_fill_level(1.0, R) == doctest::Approx(R));
    for (Real f : {0.1, 0.25, 0.4, 0.7, 0.9}) {
        const Real y = cylinder_fill_level(f, R);
        // area of the circular segment below the chord at height y: R^2 acos(-y/R) + y
        // sqrt(R^2-y^2)
        const Real seg = R * R * std::acos(-y / R) + y * std::sqrt(R * R - y * y);
        INFO("f = " << f);
        CHECK(seg / (std::numbers::pi * R * R) == doctest::Approx(f).epsilon(1e-9));
    }
}

TEST_CASE(
    "data file: atoms in order of id with their velocities; a density mismatch names the line") {
    const auto path = std::filesystem::temp_directory_path() / "gmix_placement_test.data";
    {
        std::ofstream o(path);
        o << "LAMMPS data file\n\n2 atoms\n1 atom types\n\nAtoms # sphere\n\n"
             "2 1 0.002 650 0.1 0.2 0.3\n1 1 0.004 650 -0.1 0 0\n\nVelocities\n\n"
             "2 1 2 3 4 5 6\n";
    }
    const DataFileAtoms a = read_data_file(path.string(), 650);
    REQUIRE(a.ids.size() == 2);
    CHECK(a.ids[0] == 1);
    CHECK(a.radii[0] == doctest::Approx(0.002));
    CHECK(a.radii[1] == doctest::Approx(0.001));
    CHECK(a.positions[1].y() == doctest::Approx(0.2));
    CHECK(a.velocities[0].norm() == 0.0);
    CHECK(a.velocities[1].z() == doctest::Approx(3));
    CHECK(a.omegas[1].x() == doctest::Approx(4));
    try {
        (void)read_data_file(path.string(), 900);
        FAIL("a density of 650 against a species of 900 must be refused");
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).find(":8: density 650 differs") != std::string::npos);
    }
    std::filesystem::remove(path);
}
