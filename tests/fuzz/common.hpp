#pragma once
// Shared by the libFuzzer targets: the plugin registry (scanned once), a scratch folder, and
// the rule that every input either builds or fails with one of gmix's own errors. Any other
// exception (std::out_of_range, std::bad_alloc, a yaml-cpp or HDF5 message) is a finding, as
// is every crash, leak or undefined behaviour the sanitizers report.
#include <gmix/config/params.hpp>
#include <gmix/plugin/registry.hpp>
#include <gmix/scene/scene.hpp>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace gmix::fuzz {

inline PluginRegistry& registry() {
    static PluginRegistry* reg = [] {
        auto* r = new PluginRegistry;
        r->scan(PluginRegistry::default_dirs());
        if (r->components().empty()) {
            std::fprintf(stderr, "fuzz: no plugins found (set GMIX_PLUGIN_PATH)\n");
            std::abort();
        }
        return r;
    }();
    return *reg;
}

/// A private scratch folder of this process.
inline const std::string& scratch() {
    static const std::string dir = [] {
        std::string d =
            (std::filesystem::temp_directory_path() / ("gmix-fuzz-" + std::to_string(::getpid())))
                .string();
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

inline std::string write_file(const std::string& name, const std::uint8_t* data, std::size_t n) {
    const std::string p = scratch() + "/" + name;
    std::ofstream o(p, std::ios::binary | std::ios::trunc);
    o.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n));
    return p;
}

/// Build the scene of a config file in check mode (nothing runs); gmix's errors are expected.
inline std::unique_ptr<Scene> check(const std::string& config_path) {
    Params root = Params::from_file(config_path);
    BuildOptions opt;
    opt.check_only = true;
    opt.out_dir = scratch() + "/out";
    return Scene::build(root, registry(), opt);
}

} // namespace gmix::fuzz
