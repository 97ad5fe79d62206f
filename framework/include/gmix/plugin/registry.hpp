#pragma once
// PluginRegistry: loads plugin files (dlopen RTLD_NOW | RTLD_LOCAL), checks ABI and build id, and
// creates components by (kind, name). Plugins are never unloaded.
#include <gmix/scene/component.hpp>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

struct gmix_component_desc;

namespace gmix {

struct ComponentInfo {
    Kind kind;
    std::string name;
    unsigned slots = 0;
    std::string summary;
    std::string plugin;  // plugin name
    std::string version; // plugin version
    std::string file;    // path of the .so
    /// A contact model made of laws: the laws' names in order (hertz_mindlin_rolling: hertz,
    /// mindlin, rolling); empty for any other component.
    std::vector<std::string> parts;
    const gmix_component_desc* desc = nullptr;
};

struct ComponentDeleter {
    void (*destroy)(void*) = nullptr;
    void operator()(Component* c) const {
        if (c && destroy) destroy(c);
    }
};
using ComponentPtr = std::unique_ptr<Component, ComponentDeleter>;

class GMIX_API PluginRegistry {
public:
    PluginRegistry();
    ~PluginRegistry();
    PluginRegistry(const PluginRegistry&) = delete;
    PluginRegistry& operator=(const PluginRegistry&) = delete;

    /// The default search folders: the plugin folder next to the running kernel library (build
    /// tree and install prefix share the layout lib/gmix/plugins), then GMIX_PLUGIN_PATH.
    static std::vector<std::string> default_dirs();
    /// Load every libgmix_*.so in the folders. A file that fails is skipped with a warning; its
    /// error is given again if a config later asks for a component it would have provided.
    void scan(const std::vector<std::string>& dirs);
    /// Load one file; throws PluginError on any failure (not a plugin, ABI, build id, duplicate).
    void load(const std::string& path);

    const ComponentInfo* find(Kind kind, const std::string& name) const;
    /// The laws a contact model is made of (ComponentInfo::parts), or {name} when it is not
    /// composed, not a contact model or not known.
    std::vector<std::string> parts(Kind kind, const std::string& name) const;
    std::vector<std::string> names(Kind kind) const;
    const std::vector<ComponentInfo>& components() const { return components_; }
    const std::vector<std::string>& warnings() const { return warnings_; }
    /// Plugin files loaded: (name, version, file).
    std::vector<std::array<std::string, 3>> plugins() const;

    /// Create a component; p is its config node. Throws ConfigError naming the valid names, the
    /// file a missing plugin would be, or the component's own error (constructor exceptions).
    ComponentPtr create(Kind kind, const std::string& name, Params& p) const;

private:
    void load_impl(const std::string& path, bool from_scan);
    std::vector<ComponentInfo> components_;
    std::vector<std::string> warnings_;
    std::vector<std::pair<std::string, std::string>> failed_; // (file, error)
    std::vector<std::string> loaded_files_;
    std::vector<std::array<std::string, 3>> plugins_;
};

} // namespace gmix
