#pragma once
// TrajectoryReader: frames of an H5MD trajectory written by h5md_writer, for offline analysis
// (gmix analyze). Rows are particles by id; a frame holds the rows whose id is >= 0.
#include <gmix/core/types.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gmix {

struct TrajectoryFrame {
    std::int64_t step = 0;
    Real t = 0;
    std::vector<std::int64_t> id;
    std::vector<Vec3> x, v, omega; // v, omega empty when not stored
    std::vector<Real> radius, mass;
    std::vector<std::int32_t> species;
};

class GMIX_API TrajectoryReader {
public:
    /// Opens path (throws ConfigError naming the file and what is missing).
    explicit TrajectoryReader(const std::string& path, const std::string& group = "all");
    ~TrajectoryReader();
    TrajectoryReader(const TrajectoryReader&) = delete;
    TrajectoryReader& operator=(const TrajectoryReader&) = delete;

    std::size_t frames() const { return steps_.size(); }
    std::size_t rows() const { return rows_; }
    const std::vector<std::int64_t>& steps() const { return steps_; }
    const std::vector<Real>& times() const { return times_; }
    Real dt() const { return dt_; } // the run's time step (s), from /parameters
    const std::vector<std::string>& species_names() const { return species_names_; }
    const std::vector<Real>& species_density() const { return species_density_; }
    bool has(const std::string& field) const;
    /// Frame k (0 <= k < frames()).
    void read(std::size_t k, TrajectoryFrame& f) const;
    const std::string& path() const { return path_; }

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
    std::string path_, group_;
    std::size_t rows_ = 0;
    std::vector<std::int64_t> steps_;
    std::vector<Real> times_, species_density_, mass_; // mass_: per row (empty: not stored)
    std::vector<std::string> species_names_;
    Real dt_ = 0;
};

} // namespace gmix
