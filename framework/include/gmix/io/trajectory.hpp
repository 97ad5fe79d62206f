#pragma once
// TrajectoryReader: the frames of a recorded run, for offline analysis (gmix analyze). A reader
// plugin (GMIX_READER) implements it for one file format; the h5md plugin reads what its
// h5md_writer observer writes. Rows are particles; a frame holds the rows that exist then.
#include <gmix/plugin/registry.hpp>
#include <gmix/scene/component.hpp>

#include <memory>
#include <string>
#include <vector>

namespace gmix {

struct TrajectoryFrame {
    std::int64_t step = 0;
    Real t = 0;
    std::vector<std::int64_t> id;
    std::vector<Vec3> x, v, omega;  // v, omega empty when not stored
    std::vector<Real> radius, mass; // mass NaN when not stored
    std::vector<std::int32_t> species;
};

class GMIX_API TrajectoryReader : public Component {
public:
    ~TrajectoryReader() override;
    /// Opens path: reads the frame list and run parameters and fills the members below, then
    /// calls check_metadata(). Throws ConfigError naming the file and what is missing.
    virtual void open(const std::string& path) = 0;
    /// Whether a per-particle field (position, velocity, angular_velocity, radius, species, id)
    /// is stored.
    virtual bool has(const std::string& field) const = 0;

    /// Frame k (0 <= k < frames()), checked: ids >= 0 and distinct, finite positions, positive
    /// radii, one entry per particle in every column. Throws ConfigError naming the file.
    void read(std::size_t k, TrajectoryFrame& f) const;

    std::size_t frames() const { return steps_.size(); }
    std::size_t rows() const { return rows_; }
    const std::vector<std::int64_t>& steps() const { return steps_; }
    const std::vector<Real>& times() const { return times_; }
    Real dt() const { return dt_; } // the run's time step (s)
    const std::vector<std::string>& species_names() const { return species_names_; }
    const std::vector<Real>& species_density() const { return species_density_; }
    const std::string& path() const { return path_; }

protected:
    /// The format's frame k, unchecked (read() checks it).
    virtual void read_frame(std::size_t k, TrajectoryFrame& f) const = 0;
    /// Throws ConfigError unless there is a frame, steps are >= 0 and increase, times are finite
    /// and increase, and dt is positive and finite.
    void check_metadata() const;

    std::string path_;
    std::size_t rows_ = 0; // particle rows of the file (an upper bound on a frame's particles)
    std::vector<std::int64_t> steps_;
    std::vector<Real> times_;
    std::vector<std::string> species_names_;
    std::vector<Real> species_density_; // kg/m^3, per species (may be empty)
    Real dt_ = 0;
};

using TrajectoryPtr = std::unique_ptr<TrajectoryReader, ComponentDeleter>;

/// Open path with the reader component named reader (kind reader, e.g. "h5md"). Throws
/// ConfigError naming the valid readers, the file and what is wrong.
GMIX_API TrajectoryPtr open_trajectory(const PluginRegistry& reg, const std::string& reader,
                                       const std::string& path);

} // namespace gmix
