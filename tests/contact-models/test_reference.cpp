// One reference file per composed law and fixture (LAMMPS unittest/force-styles style): forces,
// torques and contact history after a few steps, compared to tests/contact-models/reference/.
// Variants: plain (against the file), fused vs composed (equal to round-off), particle vs wall
// (a huge second sphere reproduces the plane). Regenerate with:  test_reference -u
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>
#include <gmix/testing/harness.hpp>

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

using namespace gmix;
namespace fs = std::filesystem;

namespace {
bool g_update = false;

struct Ball {
    Vec3 x, v, w;
    Real r;
};

std::string vec(const Vec3& v) {
    return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x(), v.y(), v.z());
}

std::vector<Ball> fixture(const std::string& name) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<Real> u(-1, 1);
    const Real R = 1e-3;
    if (name == "two_sphere_oblique")
        return {{Vec3(0, 0, 0), Vec3(0.2, 0.05, -0.1), Vec3(10, -20, 30), R},
                {Vec3(1.75e-3, 0.3e-3, 0.1e-3), Vec3(-0.3, 0.1, 0.0), Vec3(-5, 15, 0), 0.8 * R}};
    if (name == "wall_impact")
        return {{Vec3(0, 0.95 * R, 0), Vec3(0.3, -0.2, 0.1), Vec3(20, 0, -40), R}};
    // three draws in a fixed order (the order of a constructor's arguments is unspecified and
    // differs between compilers): z, y, x, as the reference files were written
    auto draw3 = [&] {
        const Real z = u(rng), y = u(rng), x = u(rng);
        return Vec3(x, y, z);
    };
    std::vector<Ball> b; // cluster32
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 2; ++k) {
                const Vec3 dx = draw3(), v = draw3(), w = draw3();
                b.push_back({Vec3(1.98 * R * i, 1.98 * R * j, 1.98 * R * k) + 0.01 * R * dx,
                             0.05 * v, 30 * w, R * (1 + 0.02 * u(rng))});
            }
    return b;
}

const std::map<std::string, std::string> kLaws = {
    {"linear", "  - {model: linear_spring_dashpot, kn: 2000, restitution: 0.5, mu_s: 0.5}"},
    {"hertz", "  - {model: hertz}"},
    {"hertz_mindlin", "  - {model: hertz}\n  - {model: mindlin}"},
    {"hertz_mindlin_rolling", "  - {model: hertz}\n  - {model: mindlin}\n  - {model: rolling}"},
    {"fused", "  - {model: hertz_mindlin_rolling}"},
};

std::unique_ptr<testing::Harness> build(const std::string& law, const std::vector<Ball>& balls,
                                        bool wall) {
    std::string y = "time: {dt: 1.0e-6, steps: 1}\ngravity: [0, -9.81, 0]\nspecies: [{name: a, "
                    "density: 2500}]\nparticles:\n";
    for (const auto& b : balls)
        y += fmt::format("  - {{species: a, placement: explicit, radius: {:.17g}, positions: [{}], "
                         "velocities: [{}]}}\n",
                         b.r, vec(b.x), vec(b.v));
    y += "contact:\n" + kLaws.at(law) + "\n";
    if (wall) y += "geometry: [{model: plane}]\n";
    auto h = std::make_unique<testing::Harness>(y);
    if (h->particles().has_rotation())
        for (std::size_t k = 0; k < balls.size(); ++k) h->particles().omega[k] = balls[k].w;
    return h;
}

struct State {
    std::vector<Vec3> f, t;
    std::vector<std::pair<std::uint64_t, std::vector<Real>>> hist; // touching contacts
};

State run(const std::string& law, const std::vector<Ball>& balls, bool wall, int steps = 5) {
    auto h = build(law, balls, wall);
    h->scene->advance(steps);
    State s;
    const auto& P = h->particles();
    // by particle id, and contact keys in ids: the kernel may reorder particles (spatial sort)
    s.f.resize(P.size());
    if (P.has_rotation()) s.t.resize(P.size());
    for (std::size_t k = 0; k < P.size(); ++k) {
        s.f[static_cast<std::size_t>(P.id[k])] = P.f[k];
        if (P.has_rotation()) s.t[static_cast<std::size_t>(P.id[k])] = P.torque[k];
    }
    auto id_key = [&](const ContactStore* C, std::size_t c) {
        const auto idi = static_cast<std::uint64_t>(P.id[static_cast<std::size_t>(C->i[c])]);
        if (C == &h->scene->pw_contacts()) return (C->key[c] & ~std::uint64_t{0xffffffff}) | idi;
        return (idi << 32) | static_cast<std::uint64_t>(P.id[static_cast<std::size_t>(C->j[c])]);
    };
    for (const ContactStore* C : {&h->scene->pp_contacts(), &h->scene->pw_contacts()})
        for (std::size_t c = 0; c < C->size(); ++c) {
            if (!C->touching[c]) continue;
            std::vector<Real> v;
            for (std::size_t q = 0; q < C->specs().size(); ++q)
                for (int w = 0; w < C->width(static_cast<int>(q)); ++w)
                    v.push_back(C->history(static_cast<int>(
                        q))[c * static_cast<std::size_t>(C->width(static_cast<int>(q))) +
                            static_cast<std::size_t>(w)]);
            s.hist.push_back(
                {id_key(C, c) ^ (C == &h->scene->pw_contacts() ? (1ull << 63) : 0ull), v});
        }
    std::sort(s.hist.begin(), s.hist.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    return s;
}

std::string to_yaml(const std::string& law, const std::string& fix, const State& s) {
    std::string y = fmt::format(
        "# gmix contact-model reference: {} on {} after 5 steps. Regenerate: test_reference -u\n",
        law, fix);
    y += fmt::format("law: {}\nfixture: {}\nsteps: 5\nparticles:\n", law, fix);
    for (std::size_t k = 0; k < s.f.size(); ++k)
        y += fmt::format("  - {{f: {}{}}}\n", vec(s.f[k]),
                         s.t.empty() ? "" : ", torque: " + vec(s.t[k]));
    y += s.hist.empty() ? "contacts: []\n" : "contacts:\n";
    for (const auto& [key, v] : s.hist) {
        std::string hv;
        for (Real x : v) hv += (hv.empty() ? "" : ", ") + fmt::format("{:.17g}", x);
        y += fmt::format("  - {{key: {}, history: [{}]}}\n", key, hv);
    }
    return y;
}

void check_close(const Vec3& a, const Vec3& b, Real scale, Real tol) {
    CHECK((a - b).norm() <= tol * scale);
}

Real max_norm(const std::vector<Vec3>& v) {
    Real m = 0;
    for (const auto& x : v) m = std::max(m, x.norm());
    return m;
}
} // namespace

TEST_CASE("reference files: every composed law on every fixture") {
    const fs::path dir = GMIX_REFERENCE_DIR;
    int compared = 0;
    for (const auto& [law, yaml] : kLaws) {
        if (law == "fused") continue; // compared against the composed law below
        for (const std::string fix : {"two_sphere_oblique", "wall_impact", "cluster32"}) {
            const std::string what = law + " on " + fix; // INFO cannot capture a binding
            INFO("law " << what);
            const State s = run(law, fixture(fix), fix == "wall_impact");
            const fs::path file = dir / (law + "__" + fix + ".yaml");
            if (g_update) {
                std::ofstream(file) << to_yaml(law, fix, s);
                MESSAGE("wrote " << file.string());
            }
            REQUIRE_MESSAGE(fs::exists(file),
                            "missing reference " << file.string() << " (run test_reference -u)");
            Params ref = Params::from_file(file.string());
            auto parts = ref.list("particles");
            REQUIRE(parts.size() == s.f.size());
            const Real fs_ = max_norm(s.f), ts_ = max_norm(s.t);
            for (std::size_t k = 0; k < parts.size(); ++k) {
                check_close(parts[k].get<Vec3>("f", Vec3::Zero()), s.f[k], fs_, 1e-10);
                if (!s.t.empty())
                    check_close(parts[k].get<Vec3>("torque", Vec3::Zero()), s.t[k], ts_, 1e-10);
            }
            auto cs = ref.list("contacts");
            REQUIRE(cs.size() == s.hist.size());
            for (std::size_t c = 0; c < cs.size(); ++c) {
                CHECK(static_cast<std::uint64_t>(std::stoull(cs[c].get<std::string>("key", ""))) ==
                      s.hist[c].first);
                const auto h = cs[c].get<std::vector<Real>>("history", {});
                REQUIRE(h.size() == s.hist[c].second.size());
                Real hs = 1e-300;
                for (Real x : h) hs = std::max(hs, std::fabs(x));
                for (std::size_t q = 0; q < h.size(); ++q)
                    CHECK(std::fabs(h[q] - s.hist[c].second[q]) <= 1e-10 * hs);
            }
            CHECK((!s.hist.empty() || law == "hertz" || law == "linear"));
            ++compared;
        }
    }
    CHECK(compared == 12);
}

TEST_CASE("variant: the fused hertz_mindlin_rolling equals the composed slots to round-off") {
    for (const std::string fix : {"two_sphere_oblique", "wall_impact", "cluster32"}) {
        const State a = run("hertz_mindlin_rolling", fixture(fix), fix == "wall_impact", 50);
        const State b = run("fused", fixture(fix), fix == "wall_impact", 50);
        REQUIRE(a.f.size() == b.f.size());
        const Real fs_ = max_norm(a.f), ts_ = max_norm(a.t);
        for (std::size_t k = 0; k < a.f.size(); ++k) {
            check_close(a.f[k], b.f[k], fs_, 1e-14);
            check_close(a.t[k], b.t[k], ts_, 1e-14);
        }
        REQUIRE(a.hist.size() == b.hist.size());
        for (std::size_t c = 0; c < a.hist.size(); ++c) CHECK(a.hist[c] == b.hist[c]);
    }
}

TEST_CASE("variant: a sphere against a huge sphere reproduces the sphere-wall contact") {
    for (const auto& law : {std::string("linear"), std::string("hertz_mindlin_rolling")}) {
        auto balls = fixture("wall_impact");
        const State wall = run(law, balls, true, 20);
        const Real RH = 10.0; // 1e4 x the small radius
        balls.push_back(
            {Vec3(balls[0].x.x(), -RH, balls[0].x.z()), Vec3::Zero(), Vec3::Zero(), RH});
        auto h = build(law, balls, false);
        auto& P = h->particles();
        for (int s = 0; s < 20; ++s) {
            h->scene->advance(1);
            P.x[1] = Vec3(balls[0].x.x(), -RH,
                          balls[0].x.z()); // the huge sphere stays put (infinite mass)
            P.v[1].setZero();
            if (P.has_rotation()) P.omega[1].setZero();
        }
        // the huge sphere carries gravity too: compare contact forces only
        const Vec3 gf = P.mass[0] * Vec3(0, -9.81, 0);
        INFO(law);
        CHECK((P.f[0] - gf - (wall.f[0] - gf)).norm() <= 2e-3 * (wall.f[0] - gf).norm());
        if (P.has_rotation()) CHECK((P.torque[0] - wall.t[0]).norm() <= 2e-3 * wall.t[0].norm());
    }
}

int main(int argc, char** argv) {
    std::vector<char*> args;
    for (int k = 0; k < argc; ++k) {
        if (std::strcmp(argv[k], "-u") == 0)
            g_update = true;
        else
            args.push_back(argv[k]);
    }
    doctest::Context ctx(static_cast<int>(args.size()), args.data());
    return ctx.run();
}
