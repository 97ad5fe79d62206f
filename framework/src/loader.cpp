// PluginRegistry: dlopen-based plugin loading with exact ABI and build-id checks.
#include <gmix/plugin/abi.h>
#include <gmix/plugin/build_id.hpp>
#include <gmix/plugin/registry.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;

namespace gmix {

const char* kind_name(Kind k) {
    switch (k) {
    case Kind::contact:
        return "contact";
    case Kind::geometry:
        return "geometry";
    case Kind::integrator:
        return "integrator";
    case Kind::observer:
        return "observer";
    case Kind::source:
        return "source";
    case Kind::reader:
        return "reader";
    }
    return "?";
}

Component::~Component() = default;
ContactModel::~ContactModel() = default;
Geometry::~Geometry() = default;
Integrator::~Integrator() = default;
Observer::~Observer() = default;
PostProcessor::~PostProcessor() = default;
Labeller::~Labeller() = default;
Schedule PostProcessor::schedule() const {
    Schedule s; // never due: no sample at the start, at the end or in between
    s.every_steps = std::numeric_limits<std::int64_t>::max() / 4;
    s.at_start = false;
    s.at_end = false;
    return s;
}
Source::~Source() = default;
Real Source::min_radius() const {
    const auto& r = planned_radius();
    return r.empty() ? kInf : *std::min_element(r.begin(), r.end());
}

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;

std::vector<std::string> PluginRegistry::default_dirs() {
    std::vector<std::string> dirs;
    if (const char* env = std::getenv("GMIX_PLUGIN_PATH")) {
        std::string s(env);
        std::size_t a = 0;
        while (a <= s.size()) {
            std::size_t b = s.find(':', a);
            if (b == std::string::npos) b = s.size();
            if (b > a) dirs.push_back(s.substr(a, b - a));
            a = b + 1;
        }
    }
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&PluginRegistry::default_dirs), &info) && info.dli_fname) {
        std::error_code ec;
        fs::path lib = fs::canonical(info.dli_fname, ec);
        if (!ec) dirs.push_back((lib.parent_path() / "gmix" / "plugins").string());
    }
    return dirs;
}

void PluginRegistry::scan(const std::vector<std::string>& dirs) {
    for (const auto& d : dirs) {
        std::error_code ec;
        if (!fs::is_directory(d, ec)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(d, ec)) {
            const std::string n = e.path().filename().string();
            if (n.rfind("libgmix_", 0) == 0 && e.path().extension() == ".so")
                files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        for (const auto& f : files) {
            try {
                load_impl(f.string(), true);
            } catch (const PluginError& e) {
                warnings_.push_back(fmt::format("skipped plugin file: {}", e.what()));
                failed_.push_back({f.string(), e.what()});
            }
        }
    }
}

void PluginRegistry::load(const std::string& path) {
    load_impl(path, false);
}

void PluginRegistry::load_impl(const std::string& path, bool from_scan) {
    std::error_code ec;
    if (!fs::exists(path, ec))
        throw PluginError(fmt::format("plugin file '{}' does not exist (check the path in "
                                      "'plugins:' or GMIX_PLUGIN_PATH)",
                                      path));
    const std::string canon = fs::canonical(path, ec).string();
    if (std::find(loaded_files_.begin(), loaded_files_.end(), canon) != loaded_files_.end())
        return; // already loaded (e.g. named by the config and found by the scan)

    void* h = dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char* err = dlerror();
        throw PluginError(fmt::format("not a gmix plugin: '{}' cannot be loaded as a shared "
                                      "library ({})",
                                      path, err ? err : "unknown dlopen error"));
    }
    dlerror();
    void* sym = dlsym(h, GMIX_PLUGIN_ENTRY_SYMBOL);
    if (!sym)
        throw PluginError(fmt::format("not a gmix plugin: '{}' does not export '{}' (a plugin "
                                      "must use the GMIX_PLUGIN(...) macro)",
                                      path, GMIX_PLUGIN_ENTRY_SYMBOL));
    auto entry = reinterpret_cast<gmix_plugin_entry_fn>(sym);
    const gmix_plugin_desc* d = entry();
    if (!d)
        throw PluginError(fmt::format("not a gmix plugin: '{}': {}() returned no descriptor", path,
                                      GMIX_PLUGIN_ENTRY_SYMBOL));
    if (d->abi_version != GMIX_ABI_VERSION)
        throw PluginError(fmt::format("plugin ABI mismatch: '{}' was built for gmix plugin ABI {}, "
                                      "this gmix has ABI {}; rebuild the plugin against this "
                                      "gmix's headers",
                                      path, d->abi_version, GMIX_ABI_VERSION));
    if (d->desc_size != sizeof(gmix_plugin_desc))
        throw PluginError(fmt::format("plugin ABI mismatch: '{}' has a descriptor of {} bytes, "
                                      "this gmix expects {}; rebuild the plugin",
                                      path, d->desc_size, sizeof(gmix_plugin_desc)));
    if (!d->build_id || std::strcmp(d->build_id, GMIX_BUILD_ID) != 0)
        throw PluginError(fmt::format("plugin build-id mismatch: '{}' was built as '{}', this gmix "
                                      "is '{}'; rebuild the plugin with the same compiler, C++ "
                                      "standard, Eigen and gmix version",
                                      path, d->build_id ? d->build_id : "(null)", GMIX_BUILD_ID));
    std::vector<ComponentInfo> add;
    if (d->n_components > 0 && !d->components)
        throw PluginError(fmt::format("not a gmix plugin: '{}' declares {} components but gives "
                                      "no component list",
                                      path, d->n_components));
    for (std::uint32_t k = 0; k < d->n_components; ++k) {
        const gmix_component_desc& c = d->components[k];
        if (c.kind < 1 || c.kind > 6 || !c.name || !c.create || !c.destroy)
            throw PluginError(
                fmt::format("not a gmix plugin: '{}' component {} is malformed", path, k));
        ComponentInfo info{static_cast<Kind>(c.kind),
                           c.name,
                           c.slots,
                           c.summary ? c.summary : "",
                           d->name ? d->name : "?",
                           d->version ? d->version : "?",
                           canon,
                           {},
                           &c};
        if (c.parts) {
            std::string part;
            for (const char* q = c.parts;; ++q)
                if (*q == ' ' || *q == 0) {
                    if (!part.empty()) info.parts.push_back(part);
                    part.clear();
                    if (*q == 0) break;
                } else {
                    part += *q;
                }
        }
        for (const auto& e : components_)
            if (e.kind == info.kind && e.name == info.name)
                throw PluginError(fmt::format("duplicate {} '{}': provided by both '{}' and '{}'; "
                                              "remove one of the files (or its folder from "
                                              "GMIX_PLUGIN_PATH)",
                                              kind_name(info.kind), info.name, e.file, canon));
        for (const auto& e : add)
            if (e.kind == info.kind && e.name == info.name)
                throw PluginError(fmt::format("duplicate {} '{}' twice in '{}'",
                                              kind_name(info.kind), info.name, canon));
        add.push_back(std::move(info));
    }
    (void)from_scan;
    components_.insert(components_.end(), add.begin(), add.end());
    loaded_files_.push_back(canon);
    plugins_.push_back({d->name ? d->name : "?", d->version ? d->version : "?", canon});
}

const ComponentInfo* PluginRegistry::find(Kind kind, const std::string& name) const {
    for (const auto& c : components_)
        if (c.kind == kind && c.name == name) return &c;
    return nullptr;
}

std::vector<std::string> PluginRegistry::parts(Kind kind, const std::string& name) const {
    const ComponentInfo* c = find(kind, name);
    if (c && !c->parts.empty()) return c->parts;
    return {name};
}

std::vector<std::string> PluginRegistry::names(Kind kind) const {
    std::vector<std::string> out;
    for (const auto& c : components_)
        if (c.kind == kind) out.push_back(c.name);
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::array<std::string, 3>> PluginRegistry::plugins() const {
    return plugins_;
}

ComponentPtr PluginRegistry::create(Kind kind, const std::string& name, Params& p) const {
    const ComponentInfo* info = find(kind, name);
    if (!info) {
        // A failed auto-scanned file that would have provided it?
        const std::string file = "libgmix_" + name + ".so";
        for (const auto& [f, err] : failed_)
            if (fs::path(f).filename() == file)
                throw ConfigError(fmt::format("{} model '{}' requested in {} is unavailable: {}",
                                              kind_name(kind), name, p.where(), err));
        const auto valid = names(kind);
        std::string list;
        for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
        const std::string near = nearest(name, valid);
        std::string dirs;
        for (const auto& d : default_dirs()) dirs += (dirs.empty() ? "" : ", ") + d;
        throw ConfigError(fmt::format(
            "unknown {} model '{}' in {}{}; valid {} models: {} (no loaded plugin provides it: "
            "expected a plugin file such as {} in {} or GMIX_PLUGIN_PATH, or list its path under "
            "'plugins:')",
            kind_name(kind), name, p.where(),
            near.empty() ? "" : fmt::format("; did you mean '{}'?", near), kind_name(kind),
            list.empty() ? "(none)" : list, file, dirs.empty() ? "(none)" : dirs));
    }
    p.set_component(name);
    void* raw = nullptr;
    try {
        raw = info->desc->create(&p);
    } catch (const ConfigError&) {
        throw;
    } catch (const std::exception& e) {
        throw ConfigError(fmt::format("{} '{}' (from '{}') failed to construct for {}: {}",
                                      kind_name(kind), name, info->file, p.where(), e.what()));
    } catch (...) {
        throw ConfigError(fmt::format("{} '{}' (from '{}') failed to construct for {}: unknown "
                                      "exception",
                                      kind_name(kind), name, info->file, p.where()));
    }
    if (!raw)
        throw ConfigError(fmt::format("{} '{}' (from '{}') returned no object", kind_name(kind),
                                      name, info->file));
    return ComponentPtr(static_cast<Component*>(raw), ComponentDeleter{info->desc->destroy});
}

} // namespace gmix
