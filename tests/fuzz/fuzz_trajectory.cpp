// libFuzzer target: a damaged copy of a real H5MD trajectory, opened, read frame by frame and
// analysed offline by the lacey observer.
#include "h5mutate.hpp"
#include "seed_run.hpp"

#include <gmix/io/trajectory.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace gmix;
    const std::string& seed = fuzz::seed_run();
    const std::string tr = fuzz::copy_of(seed + "/trajectory.h5", "trajectory.h5");
    fuzz::h5_mutate(tr, data, size);
    try {
        const TrajectoryPtr tp = open_trajectory(fuzz::registry(), "h5md", tr);
        const TrajectoryReader& traj = *tp;
        TrajectoryFrame fr;
        for (std::size_t k = 0; k < traj.frames(); ++k) traj.read(k, fr);
        Params an = Params::from_file(std::string(GMIX_SOURCE_DIR) +
                                      "/tests/bad-input/files/analysis.yaml");
        an.set_override("observers.lacey_axial.t_label=0");
        an.set_override("observers.cycle_time.t_label=0");
        BuildOptions opt;
        opt.offline = &traj;
        opt.out_dir = fuzz::scratch() + "/analysis";
        Scene::build(an, fuzz::registry(), opt)->analyze();
    } catch (const Error&) {
    }
    return 0;
}
