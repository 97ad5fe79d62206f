// What the accuracy map says about the settings of a configuration (gmix check).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace gmix {

/// Lines quoting an accuracy map (a YAML file written by apps/tools/accuracy_map.py) for the
/// settings found in a resolved configuration: for each of the map's axes the config sets, the
/// measured change of the answers at that value, between which measured values it lies, or that
/// it lies outside the measured range. Empty when the config sets none of the map's axes.
/// Throws std::runtime_error naming the file when the map cannot be read. parts(block, model)
/// names what a block's model is made of (the registry's laws of a composed contact model, else
/// the model itself): a map entry for model 'mindlin' applies to a 'hertz_mindlin_rolling'
/// block. A map key 'pairs.K' is the values of K in the block's 'pairs:' list, or the block's
/// own K when no pair gives one (the wall friction of the HSBR configs).
using ModelParts =
    std::function<std::vector<std::string>(const std::string& block, const std::string& model)>;
std::string accuracy_quote(const std::string& resolved_yaml, const std::string& map_path,
                           const ModelParts& parts);

} // namespace gmix
