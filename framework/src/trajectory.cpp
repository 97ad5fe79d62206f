// TrajectoryReader: the checks every reader gets, and opening a file with a reader plugin.
#include <gmix/io/trajectory.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gmix {

TrajectoryReader::~TrajectoryReader() = default;

void TrajectoryReader::check_metadata() const {
    if (steps_.empty() || times_.size() != steps_.size())
        throw ConfigError(
            fmt::format("'{}': no frames (or step and time lists differ in length)", path_));
    for (std::size_t k = 0; k < steps_.size(); ++k)
        if (steps_[k] < 0 || steps_[k] > (std::int64_t{1} << 60) ||
            (k > 0 && steps_[k] <= steps_[k - 1]))
            throw ConfigError(fmt::format("'{}': frame step numbers must be >= 0 and increase; "
                                          "frame {} has step {} (file damaged?)",
                                          path_, k, steps_[k]));
    for (std::size_t k = 0; k < times_.size(); ++k)
        if (!std::isfinite(times_[k]) || (k > 0 && !(times_[k] > times_[k - 1])))
            throw ConfigError(fmt::format("'{}': frame times must increase; frame {} has t = {} s "
                                          "after {} s (file damaged?)",
                                          path_, k, times_[k], k ? times_[k - 1] : 0.0));
    if (!(dt_ > 0) || !std::isfinite(dt_))
        throw ConfigError(
            fmt::format("'{}': the run's time step is {} s, expected > 0", path_, dt_));
}

void TrajectoryReader::read(std::size_t k, TrajectoryFrame& f) const {
    if (k >= frames()) throw Error(fmt::format("'{}': no frame {}", path_, k));
    read_frame(k, f);
    const std::size_t n = f.id.size();
    auto bad = [&](const std::string& what) {
        throw ConfigError(fmt::format("'{}': frame {} (t = {} s): {} (file damaged?)", path_, k,
                                      times_[k], what));
    };
    if (n > rows_) bad(fmt::format("{} particles in a file of {} rows", n, rows_));
    if (f.x.size() != n || f.radius.size() != n || f.species.size() != n || f.mass.size() != n ||
        (!f.v.empty() && f.v.size() != n) || (!f.omega.empty() && f.omega.size() != n))
        bad("the columns differ in length");
    for (std::size_t q = 0; q < n; ++q) {
        const Vec3& x = f.x[q];
        if (f.id[q] < 0) bad(fmt::format("a particle has id {}", f.id[q]));
        if (!std::isfinite(x.x() + x.y() + x.z()))
            bad(fmt::format("particle id {} has position ({}, {}, {}) m", f.id[q], x.x(), x.y(),
                            x.z()));
        if (!(f.radius[q] > 0) || !std::isfinite(f.radius[q]))
            bad(fmt::format("particle id {} has radius {} m", f.id[q], f.radius[q]));
        if (f.species[q] < 0)
            bad(fmt::format("particle id {} has species index {}", f.id[q], f.species[q]));
    }
    std::vector<std::int64_t> ids(f.id);
    std::sort(ids.begin(), ids.end());
    if (auto it = std::adjacent_find(ids.begin(), ids.end()); it != ids.end())
        bad(fmt::format("particle id {} appears twice", *it));
}

TrajectoryPtr open_trajectory(const PluginRegistry& reg, const std::string& reader,
                              const std::string& path) {
    if (!reg.find(Kind::reader, reader)) {
        std::string list;
        for (const auto& v : reg.names(Kind::reader)) list += (list.empty() ? "" : ", ") + v;
        throw ConfigError(fmt::format("--reader: no trajectory reader '{}'; valid readers: {} "
                                      "(a reader plugin adds one)",
                                      reader, list.empty() ? "(none loaded)" : list));
    }
    Params p = Params::from_string("{}", "--reader " + reader);
    ComponentPtr c = reg.create(Kind::reader, reader, p);
    p.finish();
    TrajectoryPtr tr(static_cast<TrajectoryReader*>(c.release()), c.get_deleter());
    tr->open(path);
    return tr;
}

} // namespace gmix
