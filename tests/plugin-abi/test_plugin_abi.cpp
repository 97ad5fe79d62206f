// Each broken plugin gives its own, expected error.
#include <doctest/doctest.h>
#include <gmix/plugin/abi.h>
#include <gmix/plugin/build_id.hpp>
#include <gmix/testing/harness.hpp>

#include <filesystem>
#include <string>

using namespace gmix;
namespace fs = std::filesystem;

namespace {
const std::string kDir = GMIX_TEST_ABI_DIR;
std::string lib(const std::string& n) {
    return kDir + "/libgmix_" + n + ".so";
}
std::string load_error(PluginRegistry& r, const std::string& path) {
    try {
        r.load(path);
    } catch (const PluginError& e) {
        return e.what();
    }
    return "(no error)";
}
const char* kScene = R"(
time: {dt: 1.0e-4, steps: 2}
species: [{name: s, density: 1000}]
particles: [{species: s, count: 1, radius: 0.001, region: {min: [0, 0, 0], max: [0.01, 0.01, 0.01]}}]
observers:
  - {model: OBS}
)";
std::string scene_error(const std::string& obs, const std::vector<std::string>& files,
                        const std::string& extra = "") {
    std::string y = kScene;
    y.replace(y.find("OBS"), 3, obs + extra);
    try {
        testing::Harness h(y, files);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}
} // namespace

TEST_CASE("not a shared library") {
    PluginRegistry r;
    const auto e = load_error(r, lib("text"));
    CHECK(e.find("not a gmix plugin: '" + lib("text") + "' cannot be loaded as a shared library") ==
          0);
}

TEST_CASE("no entry point") {
    PluginRegistry r;
    CHECK(
        load_error(r, lib("noentry")) ==
        "not a gmix plugin: '" + lib("noentry") +
            "' does not export 'gmix_plugin_entry' (a plugin must use the GMIX_PLUGIN(...) macro)");
}

TEST_CASE("ABI mismatch names both numbers and the fix") {
    PluginRegistry r;
    const auto e = load_error(r, lib("wrongabi"));
    CHECK(e.find("plugin ABI mismatch: '" + lib("wrongabi") +
                 "' was built for gmix plugin ABI 999, this gmix has ABI " +
                 std::to_string(GMIX_ABI_VERSION)) == 0);
    CHECK(e.find("rebuild the plugin") != std::string::npos);
}

TEST_CASE("build-id mismatch names both strings") {
    PluginRegistry r;
    const auto e = load_error(r, lib("wrongbuild"));
    CHECK(e.find("plugin build-id mismatch:") == 0);
    CHECK(e.find("'gcc-7 c++201703 real8 eigen3.3.0 gmix0.0'") != std::string::npos);
    CHECK(e.find(std::string("'") + GMIX_BUILD_ID + "'") != std::string::npos);
}

TEST_CASE("a plugin that declares components without a list is refused, not followed") {
    PluginRegistry r;
    const auto e = load_error(r, lib("nullcomp"));
    CHECK(e.find("not a gmix plugin: '" + lib("nullcomp") +
                 "' declares 3 components but gives no component list") == 0);
}

TEST_CASE("duplicate component names both files") {
    PluginRegistry r;
    r.load(lib("dup_a"));
    const auto e = load_error(r, lib("dup_b"));
    CHECK(e.find("duplicate observer 'dup_obs': provided by both '" +
                 fs::canonical(lib("dup_a")).string() + "' and '" +
                 fs::canonical(lib("dup_b")).string() + "'") == 0);
}

TEST_CASE("missing file") {
    PluginRegistry r;
    CHECK(load_error(r, kDir + "/libgmix_nothere.so")
              .find("plugin file '" + kDir + "/libgmix_nothere.so' does not exist") == 0);
}

TEST_CASE("a constructor that throws is reported with the plugin file and config place") {
    const auto e = scene_error("thrower", {lib("thrower")});
    CHECK(e.find("observer 'thrower' (from '" + fs::canonical(lib("thrower")).string() +
                 "') failed to construct for observers[0] (thrower) at <test>:6:5: boom: cannot "
                 "open the calibration table") == 0);
}

TEST_CASE("an unknown key of a plugin component is refused with a suggestion") {
    const auto e = scene_error("strict", {lib("strict")}, ", alpah: 2");
    CHECK(e ==
          "unknown key 'alpah' in observers[0] (strict) at <test>:6:21; did you mean 'alpha'?");
    CHECK(scene_error("strict", {lib("strict")}, ", alpha: 2") == "(no error)");
}

TEST_CASE("a contact model without time scales or a reason is refused; so are unregistered slots") {
    auto contact_error = [](const std::string& model) {
        std::string y = kScene;
        y.replace(y.find("observers:"), std::string::npos, "contact: {model: " + model + "}\n");
        try {
            testing::Harness h(y, {lib("silent")});
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    const std::string e = contact_error("silent");
    CHECK(e.find("contact model 'silent' reports no time scale") != std::string::npos);
    CHECK(e.find("TimeScales::none") != std::string::npos);
    const std::string g = contact_error("greedy");
    CHECK(g.find("contact model 'greedy' fills slot(s) tangential beyond the slots it registered "
                 "(normal)") != std::string::npos);
}

TEST_CASE("unknown model lists the valid names and the expected file") {
    const auto e = scene_error("enrgy", {});
    CHECK(e.find("unknown observer model 'enrgy' in observers[0] at <test>:6:5; did you mean "
                 "'energy'?; valid observer models: cg_angular_velocity, cycle_dispersion, "
                 "cycle_time, diffusion_model, drum_angle, einstein_dispersion, energy, "
                 "h5md_writer, heap_angle, lacey, mixing_labels, packing_fraction, power_draw, "
                 "progress") == 0);
    CHECK(e.find("libgmix_enrgy.so") != std::string::npos);
}

TEST_CASE("scanning skips broken files with warnings and keeps the good ones") {
    PluginRegistry r;
    r.scan({kDir});
    CHECK(r.find(Kind::observer, "thrower") != nullptr);
    CHECK(r.find(Kind::observer, "dup_obs") != nullptr); // first of the two wins in a scan
    bool saw_text = false, saw_abi = false, saw_dup = false;
    for (const auto& w : r.warnings()) {
        saw_text |= w.find("libgmix_text.so") != std::string::npos;
        saw_abi |= w.find("plugin ABI mismatch") != std::string::npos;
        saw_dup |= w.find("duplicate observer 'dup_obs'") != std::string::npos;
    }
    CHECK(saw_text);
    CHECK(saw_abi);
    CHECK(saw_dup);
    // a config asking for what a failed scanned file would provide gets that file's error
    Params p = Params::from_string("model: wrongabi\n", "<t>");
    try {
        r.create(Kind::observer, "wrongabi", p);
        CHECK(false);
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()).find("is unavailable: plugin ABI mismatch") !=
              std::string::npos);
    }
}
