#pragma once
// Test harness for plugin authors: build a small scene from an inline YAML string and load the
// plugins from the default folders (GMIX_PLUGIN_PATH, then lib/gmix/plugins next to libgmix)
// and/or given plugin files, exactly as gmix does.
//
//   gmix::testing::Harness h(R"(
//     time: {dt: 1e-6, steps: 100}
//     ...)", {"/path/to/libgmix_my_plugin.so"});
//   h.scene->advance(100);
#include <gmix/scene/scene.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gmix::testing {

struct Harness {
    PluginRegistry registry;
    std::unique_ptr<Scene> scene;

    explicit Harness(const std::string& yaml, const std::vector<std::string>& plugin_files = {},
                     const std::vector<std::string>& overrides = {}, bool scan_defaults = true,
                     const std::string& out_dir = "") {
        if (scan_defaults) registry.scan(PluginRegistry::default_dirs());
        for (const auto& f : plugin_files) registry.load(f);
        Params root = Params::from_string(yaml, "<test>");
        for (const auto& o : overrides) root.set_override(o);
        BuildOptions opt;
        opt.out_dir = out_dir;
        scene = Scene::build(root, registry, opt);
    }
    ParticleStore& particles() { return scene->particles(); }
};

} // namespace gmix::testing
