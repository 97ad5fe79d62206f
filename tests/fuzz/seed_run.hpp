#pragma once
// The fuzz targets for checkpoints and trajectories damage copies of files written by a real
// run: the small stirred bed of the examples, 0.05 s, a checkpoint at the end and 6 frames.
#include "common.hpp"

#include <gmix/scene/scene.hpp>

namespace gmix::fuzz {

inline Params seed_config() {
    Params root =
        Params::from_file(std::string(GMIX_SOURCE_DIR) + "/configs/examples/study_tiny_scene.yaml");
    // the agitator turns from t = 0, so that every observer samples from the start
    for (const char* s : {"time.end=0.05", "checkpoint.at_end=true",
                          "geometry.agitator.start_time=0", "geometry.agitator.spin_up=0",
                          "observers.h5md_writer.interval=0.01", "observers.lacey_axial.t_label=0",
                          "observers.lacey_radial.t_label=0", "observers.cycle_time.t_label=0",
                          "observers.cycle_dispersion.t_label=0", "observers.einstein.t_label=0",
                          "observers.cg.t_label=0", "observers.power_draw.average_from=0"})
        root.set_override(s);
    return root;
}

/// The folder of the seed run (made once per process).
inline const std::string& seed_run() {
    static const std::string dir = [] {
        const std::string d = scratch() + "/seed";
        BuildOptions opt;
        opt.out_dir = d;
        auto scene = Scene::build(seed_config(), registry(), opt);
        scene->run();
        return d;
    }();
    return dir;
}

inline std::string copy_of(const std::string& src, const std::string& name) {
    const std::string dst = scratch() + "/" + name;
    std::filesystem::copy_file(src, dst, std::filesystem::copy_options::overwrite_existing);
    return dst;
}

} // namespace gmix::fuzz
