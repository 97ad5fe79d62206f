#include "accuracy_quote.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace gmix {

namespace {

std::optional<YAML::Node> at(YAML::Node n, const std::string& dotted) {
    std::stringstream ss(dotted);
    std::string part;
    while (std::getline(ss, part, '.')) {
        if (!n.IsMap() || !n[part]) return std::nullopt;
        n.reset(n[part]); // not n = n[part]: that would overwrite the config's own node
    }
    return n;
}

/// A composed law ("hertz_mindlin_rolling") carries the keys of each of its laws.
bool model_matches(const YAML::Node& el, const std::string& block, const std::string& model,
                   const ModelParts& parts) {
    if (model.empty()) return true;
    if (!el.IsMap() || !el["model"]) return false;
    const auto has = parts(block, el["model"].as<std::string>());
    return std::find(has.begin(), has.end(), model) != has.end();
}

constexpr const char* kPairsPrefix = "pairs.";

/// The config's values for an axis of the map (several when the block is a list).
std::vector<YAML::Node> config_values(const YAML::Node& cfg, const std::string& block,
                                      const std::string& model, const std::string& key,
                                      const ModelParts& parts) {
    std::vector<YAML::Node> out;
    const YAML::Node b = cfg[block];
    if (!b) return out;
    auto one = [&](const YAML::Node& el) {
        if (!model_matches(el, block, model, parts)) return;
        if (key.starts_with(kPairsPrefix)) { // the pairs' values, else the block's own
            const std::string k = key.substr(std::string(kPairsPrefix).size());
            bool any = false;
            if (el["pairs"] && el["pairs"].IsSequence())
                for (const auto& p : el["pairs"])
                    if (p[k]) {
                        out.push_back(p[k]);
                        any = true;
                    }
            if (!any && el[k]) out.push_back(el[k]);
            return;
        }
        if (auto v = at(el, key)) out.push_back(*v);
    };
    if (b.IsSequence())
        for (const auto& el : b) one(el);
    else
        one(b);
    return out;
}

std::optional<double> number(const YAML::Node& n) {
    if (!n.IsScalar()) return std::nullopt;
    try {
        return n.as<double>();
    } catch (const YAML::Exception&) {
        return std::nullopt;
    }
}

struct Entry {
    YAML::Node value;
    std::string setting, says;
    double rel_cost = 1;
};

} // namespace

std::string accuracy_quote(const std::string& resolved_yaml, const std::string& map_path,
                           const ModelParts& parts) {
    YAML::Node map;
    try {
        map = YAML::LoadFile(map_path);
    } catch (const YAML::Exception& e) {
        throw std::runtime_error(
            fmt::format("accuracy map '{}': cannot read it ({})", map_path, e.what()));
    }
    if (!map["entries"] || !map["entries"].IsSequence())
        throw std::runtime_error(fmt::format(
            "accuracy map '{}': no 'entries' list (write it with apps/tools/accuracy_map.py)",
            map_path));
    const YAML::Node cfg = YAML::Load(resolved_yaml);
    // the map's axes in file order, each with its measured values
    std::vector<std::tuple<std::string, std::string, std::string>> order;
    std::map<std::tuple<std::string, std::string, std::string>, std::vector<Entry>> axes;
    std::size_t k = 0;
    for (const auto& e : map["entries"]) {
        auto text = [&](const char* key, bool required) {
            if (e.IsMap() && e[key] && e[key].IsScalar()) return e[key].Scalar();
            if (required || (e.IsMap() && e[key]))
                throw std::runtime_error(fmt::format(
                    "accuracy map '{}': entries[{}] needs '{}' as text (an entry is {{block, "
                    "model, key, value, setting, says, relative_cost}}; write the map with "
                    "apps/tools/accuracy_map.py)",
                    map_path, k, key));
            return std::string();
        };
        const std::string block = text("block", true), model = text("model", false),
                          key = text("key", true);
        const auto id = std::make_tuple(block, model, key);
        text("value", true);
        double cost = 1;
        try {
            cost = e["relative_cost"] ? e["relative_cost"].as<double>() : 1.0;
        } catch (const YAML::Exception&) {
            throw std::runtime_error(fmt::format(
                "accuracy map '{}': entries[{}].relative_cost must be a number", map_path, k));
        }
        if (!axes.count(id)) order.push_back(id);
        axes[id].push_back({e["value"], text("setting", true), text("says", true), cost});
        ++k;
    }
    std::string lines;
    for (const auto& id : order) {
        const auto& [block, model, key] = id;
        auto& es = axes[id];
        for (const auto& v : config_values(cfg, block, model, key, parts)) {
            const auto x = number(v);
            const Entry* hit = nullptr;
            for (const auto& e : es) {
                const auto y = number(e.value);
                if (x && y ? std::fabs(*x - *y) <= 1e-9 * std::max(std::fabs(*y), 1e-300)
                           : v.Scalar() == e.value.Scalar())
                    hit = &e;
            }
            const std::string what =
                key.starts_with(kPairsPrefix) ? block + " " + key : block + "." + key;
            if (hit) {
                lines += fmt::format("    {}: {} (cost x {:.2f})\n", hit->setting, hit->says,
                                     hit->rel_cost);
                continue;
            }
            if (!x) {
                lines += fmt::format("    {} = {}: not measured\n", what, v.Scalar());
                continue;
            }
            const Entry *lo = nullptr, *hi = nullptr, *first = nullptr, *last = nullptr;
            for (const auto& e : es) {
                const auto y = number(e.value);
                if (!y) continue;
                if (*y < *x && (!lo || *y > *number(lo->value))) lo = &e;
                if (*y > *x && (!hi || *y < *number(hi->value))) hi = &e;
                if (!first || *y < *number(first->value)) first = &e;
                if (!last || *y > *number(last->value)) last = &e;
            }
            if (lo && hi)
                lines += fmt::format("    {} = {}: between {} ({}) and {} ({})\n", what, v.Scalar(),
                                     lo->setting, lo->says, hi->setting, hi->says);
            else if (first)
                lines += fmt::format("    {} = {}: outside the measured range ({} ... {})\n", what,
                                     v.Scalar(), first->setting, last->setting);
        }
    }
    if (lines.empty()) return {};
    return fmt::format("  accuracy map ({}; {}; {}):\n{}", map["scene"].as<std::string>(""),
                       map["noise"].as<std::string>(""), map["source"].as<std::string>(map_path),
                       lines);
}

} // namespace gmix
