// What the accuracy map says about the settings of a configuration (gmix check).
#pragma once

#include <string>

namespace gmix {

/// Lines quoting an accuracy map (a YAML file written by apps/tools/accuracy_map.py) for the
/// settings found in a resolved configuration: for each of the map's axes the config sets, the
/// measured change of the answers at that value, between which measured values it lies, or that
/// it lies outside the measured range. Empty when the config sets none of the map's axes.
/// Throws std::runtime_error naming the file when the map cannot be read.
std::string accuracy_quote(const std::string& resolved_yaml, const std::string& map_path);

} // namespace gmix
