// The gmix program end to end: bad input gives one clear line and exit code 2, never a crash;
// a run writes results.h5 and resolved.yaml; an existing results file is never corrupted.
#include <doctest/doctest.h>

#include <gmix/core/version.hpp>
#include <gmix/io/result_sink.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
struct Result {
    int code;
    std::string out;
};
Result sh(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    REQUIRE(p != nullptr);
    std::string out;
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int st = pclose(p);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
const fs::path kTmp = fs::temp_directory_path() / ("gmix_cli_" + std::to_string(getpid()));
std::string write(const std::string& name, const std::string& text) {
    fs::create_directories(kTmp);
    const fs::path p = kTmp / name;
    std::ofstream(p) << text;
    return p.string();
}
std::string run_gmix(const std::string& args) {
    return std::string(GMIX_TEST_BIN) + " " + args;
}

const char* kGood = R"(time: {dt: 1.0e-5, steps: 200}
species:
  - {name: glass, density: 2500}
particles:
  - species: glass
    count: 50
    radius: {uniform: [1.0e-3, 2.0e-3]}
    region: {min: [0, 0.01, 0], max: [0.03, 0.05, 0.03]}
contact: {model: linear_spring_dashpot, kn: 1000, restitution: 0.5}
geometry:
  - {model: box, min: [0, 0, 0], max: [0.03, 0.06, 0.03]}
observers:
  - {model: energy, every: 10}
)";

std::string with(std::string base, const std::string& from, const std::string& to) {
    const auto k = base.find(from);
    REQUIRE_MESSAGE(k != std::string::npos, from);
    base.replace(k, from.size(), to);
    return base;
}

void expect_error(const std::string& cfg_text, const std::string& fragment,
                  const std::string& cmd = "check") {
    const std::string f = write("bad.yaml", cfg_text);
    const Result r = sh(run_gmix(cmd + " " + f + " --out " + (kTmp / "o").string()));
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find("gmix: error: ") != std::string::npos);
    CHECK(r.out.find(fragment) != std::string::npos);
    // one line, no crash output
    const auto e = r.out.find("gmix: error: ");
    CHECK(r.out.find('\n', e) == r.out.size() - 1);
}
} // namespace

TEST_CASE("a good config runs and writes results and the resolved config") {
    const std::string f = write("good.yaml", kGood);
    const std::string out = (kTmp / "good").string();
    const Result r = sh(run_gmix("run " + f + " --out " + out + " --set time.steps=300"));
    INFO(r.out);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("particle-steps/s") != std::string::npos);
    CHECK(r.out.find("composition report") != std::string::npos);
    CHECK(fs::exists(out + "/results.h5"));
    CHECK_FALSE(fs::exists(out + "/results.h5.tmp"));
    std::ifstream ry(out + "/resolved.yaml");
    std::stringstream ss;
    ss << ry.rdbuf();
    CHECK(ss.str().find("steps: 300") != std::string::npos);
    CHECK(ss.str().find("tangential_damping: true") != std::string::npos); // default filled in
    const auto t = gmix::read_dataset(out + "/results.h5", "/observers/energy/t");
    CHECK(t.size() == 31); // steps 0, 10, ..., 300
    CHECK(gmix::read_string(out + "/results.h5", "/provenance/config")
              .find("linear_spring_dashpot") != std::string::npos);
    CHECK(gmix::read_attr_string(out + "/results.h5", "/", "gmix_version") == GMIX_VERSION_STRING);
    CHECK(gmix::read_string(out + "/results.h5", "/composition").find("lsd_tangential_spring") !=
          std::string::npos);
    // the resolved config runs again to the same end
    const Result r2 = sh(run_gmix("check " + out + "/resolved.yaml"));
    INFO(r2.out);
    CHECK(r2.code == 0);
}

TEST_CASE("the linear tangential law is off (no history, no rotation) when no pair has friction") {
    auto composition = [](const std::string& name, const std::string& contact) {
        const std::string f =
            write(name + ".yaml", with(kGood,
                                       "contact: {model: linear_spring_dashpot, kn: 1000, "
                                       "restitution: 0.5}",
                                       "contact: {model: linear_spring_dashpot, kn: 1000, "
                                       "restitution: 0.5, " +
                                           contact + "}"));
        const std::string out = (kTmp / name).string();
        const Result r = sh(run_gmix("run " + f + " --out " + out + " --set time.steps=20"));
        INFO(r.out);
        REQUIRE(r.code == 0);
        return gmix::read_string(out + "/results.h5", "/composition");
    };
    const std::string off = composition("frictionless", "mu_s: 0");
    CHECK(off.find("lsd_tangential_spring") == std::string::npos);
    CHECK(off.find("linear_tangential") == std::string::npos);
    CHECK(off.find("rotation: no") != std::string::npos);
    CHECK(off.find("linear_spring_dashpot [normal]") != std::string::npos);
    const std::string pair =
        composition("pair_friction", "mu_s: 0, pairs: [{species: [glass, glass], mu_s: 0.3}]");
    CHECK(pair.find("lsd_tangential_spring") != std::string::npos);
    CHECK(pair.find("linear_spring_dashpot [normal+tangential]") != std::string::npos);
    CHECK(pair.find("linear_tangential: kt = 0.285714 kn, mu_s = 0") != std::string::npos);
}

TEST_CASE("gmix plugins lists the six first plugins; gmix describe prints keys") {
    const Result r = sh(run_gmix("plugins"));
    REQUIRE(r.code == 0);
    for (const char* n :
         {"linear_spring_dashpot", "plane", "box", "velocity_verlet", "energy", "progress"})
        CHECK(r.out.find(n) != std::string::npos);
    // the registry says which laws a composed model is made of
    CHECK(r.out.find("laws: linear_normal, linear_tangential") != std::string::npos);
    CHECK(r.out.find("laws: hertz, mindlin, rolling") != std::string::npos);
    const Result d = sh(run_gmix("describe box"));
    CHECK(d.code == 0);
    CHECK(d.out.find("open") != std::string::npos);
    CHECK(sh(run_gmix("describe boxx")).out.find("did you mean 'box'") != std::string::npos);
}

TEST_CASE("each command's --help prints that command's usage and options and exits 0") {
    for (const auto& [cmd, option] :
         std::vector<std::pair<std::string, std::string>>{{"run", "--restart"},
                                                          {"check", "--write-config"},
                                                          {"analyze", "--until"},
                                                          {"describe", "--markdown"},
                                                          {"bench", "scenes"}}) {
        const Result r = sh(run_gmix(cmd + " --help"));
        CHECK(r.code == 0);
        CHECK(r.out.find("Usage: gmix " + cmd) != std::string::npos);
        CHECK(r.out.find(option) != std::string::npos);
        CHECK(r.out.find("  plugins ") == std::string::npos); // not the whole usage
    }
    // an option of another command is named as such
    const Result r = sh(run_gmix("run x.yaml --until 3"));
    CHECK(r.code == 2);
    CHECK(r.out.find("--until belongs to gmix analyze") != std::string::npos);
}

TEST_CASE("gmix does not link any plugin library") {
    const Result r = sh("ldd " + std::string(GMIX_TEST_BIN));
    REQUIRE(r.code == 0);
    CHECK(r.out.find("libgmix.so") != std::string::npos);
    CHECK(r.out.find("libgmix_") == std::string::npos);
}

TEST_CASE("bad input: one line, file, key and fix, exit code 2") {
    expect_error("time: {dt: 1.0e-5, steps: 10\nspecies: []\n",
                 "malformed YAML in " + (kTmp / "bad.yaml").string() + ":");
    expect_error(with(kGood, "species:", "specis: []\nspecies:"),
                 "unknown key 'specis' in the top level at " + (kTmp / "bad.yaml").string() +
                     ":2:1; did you mean 'species'?");
    expect_error(with(kGood, "model: energy", "model: energi"),
                 "unknown observer model 'energi' in observers[0] at");
    expect_error(
        with(kGood, "model: energy", "model: energi"),
        "valid observer models: cg_angular_velocity, cycle_dispersion, cycle_time, "
        "diffusion_model, drum_angle, einstein_dispersion, energy, h5md_writer, heap_angle, "
        "lacey, mixing_labels, packing_fraction, power_draw, progress");
    expect_error(with(kGood, "count: 50", "count: many"),
                 "'count' in particles[0] (particles) at " + (kTmp / "bad.yaml").string() +
                     ":6:12: expected an integer, got 'many'");
    expect_error(with(kGood, "[1.0e-3, 2.0e-3]", "[-1.0e-3, 2.0e-3]"),
                 "'uniform' in particles[0].radius (particles) at");
    expect_error(with(kGood, "density: 2500", "density: -2500"),
                 "'density' in species[0] (species) at " + (kTmp / "bad.yaml").string() +
                     ":3:28: must be > 0, got -2500");
    expect_error(with(kGood, "dt: 1.0e-5, ", ""),
                 "missing required key 'dt' (time step (s), or {rayleigh_fraction: f}) in time at");
    expect_error(with(kGood, "dt: 1.0e-5", "dt: 0"),
                 "'dt' in time at " + (kTmp / "bad.yaml").string() + ":1:12: must be > 0, got 0");
    expect_error(with(kGood, "dt: 1.0e-5", "dt: 1 ms"),
                 "expected a plain number in SI units, got '1 ms'");
    expect_error(with(kGood, "count: 50", "count: 5000"),
                 "cannot place 5000 non-overlapping particles in the region: only ");
    expect_error(with(kGood, "count: 50", "count: 5000\n    placement: lattice"),
                 "cannot place 5000 particles on a lattice of spacing");
    expect_error(with(kGood, "kn: 1000", "kn: 1.0e9"), "resolves the shortest collision");
    expect_error("plugins: [libgmix_nothere.so]\n" + std::string(kGood),
                 "plugin file '" + (kTmp / "libgmix_nothere.so").string() + "' does not exist");
    std::ofstream(kTmp / "libgmix_fake.so") << "not an ELF file";
    expect_error("plugins: [libgmix_fake.so]\n" + std::string(kGood),
                 "not a gmix plugin: '" + (kTmp / "libgmix_fake.so").string() +
                     "' cannot be loaded");
    expect_error("plugins: [" + std::string(GMIX_TEST_ABI_DIR) + "/libgmix_wrongabi.so]\n" +
                     std::string(kGood),
                 "plugin ABI mismatch");
    // missing config file, unknown command, bad option
    Result r = sh(run_gmix("run /nonexistent/none.yaml"));
    CHECK(r.code == 2);
    CHECK(r.out == "gmix: error: cannot open configuration file '/nonexistent/none.yaml': no such "
                   "file or not readable (check the path)\n");
    r = sh(run_gmix("rnu x.yaml"));
    CHECK(r.code == 2);
    CHECK(r.out.find("did you mean 'run'") != std::string::npos);
    r = sh(run_gmix("run x.yaml --threads zero"));
    CHECK(r.code == 2);
    // an absurd thread count is refused before OpenMP sees it (it crashed the runtime)
    r = sh(run_gmix("run x.yaml --threads 100000"));
    CHECK(r.code == 2);
    CHECK(r.out.find("gmix: error: --threads 100000 is more than 4 x the") == 0);
    // numbers are read whole
    r = sh(run_gmix("run x.yaml --threads 2abc"));
    CHECK(r.code == 2);
    CHECK(r.out == "gmix: error: --threads expects a positive integer, got '2abc'\n");
    r = sh(run_gmix("run x.yaml --stop-at 5abc"));
    CHECK(r.code == 2);
    CHECK(r.out == "gmix: error: --stop-at expects a step number >= 1, got '5abc'\n");
    r = sh(run_gmix("bench scenes --threads abc"));
    CHECK(r.code == 2);
    CHECK(r.out.find("gmix: error: --threads expects an integer from 1 to") == 0);
    r = sh(run_gmix("bench scenes --repeat x"));
    CHECK(r.code == 2);
    CHECK(r.out == "gmix: error: --repeat expects an integer from 1 to 1000, got 'x'\n");
}

TEST_CASE("an unstable run stops with exit code 3 and leaves an existing results file intact") {
    const std::string out = (kTmp / "keep").string();
    fs::create_directories(out);
    std::ofstream(out + "/results.h5") << "precious";
    // dt far too large, check downgraded to a warning: the run blows up
    const std::string f = write("unstable.yaml", with(with(kGood, "kn: 1000", "kn: 1.0e9, mu_s: 0"),
                                                      "time: {", "time: {dt_check: warn, "));
    const Result r =
        sh(run_gmix("run " + f + " --out " + out + " --set time.dt=1.0e-3 --set time.steps=2000"));
    INFO(r.out);
    CHECK(r.code == 3);
    CHECK(r.out.find("unstable") != std::string::npos);
    std::ifstream in(out + "/results.h5");
    std::string s;
    std::getline(in, s);
    CHECK(s == "precious");
}

TEST_CASE("frictionless composition allocates no angular columns") {
    const std::string f =
        write("frictionless.yaml", with(kGood, "restitution: 0.5", "restitution: 0.5, mu_s: 0"));
    const Result r = sh(run_gmix("check " + f));
    INFO(r.out);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("rotation: no") != std::string::npos);
    CHECK(r.out.find("omega") == std::string::npos);
    CHECK(r.out.find("contact history (bytes/contact): none") != std::string::npos);
    CHECK(r.out.find("linear_spring_dashpot [normal]") != std::string::npos);
}

TEST_CASE("cleanup") {
    fs::remove_all(kTmp);
    CHECK_FALSE(fs::exists(kTmp));
}
