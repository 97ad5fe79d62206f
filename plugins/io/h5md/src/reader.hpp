#pragma once
// The h5md reader: frames of a trajectory written by h5md_writer, for gmix analyze. It reads the
// particle group 'all', or the only group of the file. No keys.
#include <gmix/io/trajectory.hpp>

#include <hdf5.h>

namespace gmix::h5md {

class H5mdReader final : public TrajectoryReader {
public:
    explicit H5mdReader(Params&);
    ~H5mdReader() override;
    H5mdReader(const H5mdReader&) = delete;
    H5mdReader& operator=(const H5mdReader&) = delete;
    void open(const std::string& path) override;
    bool has(const std::string& field) const override;

protected:
    void read_frame(std::size_t k, TrajectoryFrame& f) const override;

private:
    /// A whole dataset (frame < 0) or the hyperslab of one frame of a [frames, rows(, 3)] one.
    template <class T>
    bool read(const std::string& p, hid_t mem, std::vector<T>& out, long frame = -1,
              std::size_t per_frame = 0) const;
    hid_t file_ = -1;
    std::string group_;
    std::vector<Real> mass_; // per row (empty: not stored)
};

} // namespace gmix::h5md
