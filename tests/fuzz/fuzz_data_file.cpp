// libFuzzer target: a LAMMPS data file placed by a small scene (placement: file) over a plane,
// built in check mode: the reader, the sanity checks and the wall-overlap check.
#include "common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace gmix;
    const std::string atoms = fuzz::write_file("atoms.data", data, size);
    const std::string cfg = fuzz::scratch() + "/data_scene.yaml";
    {
        std::ofstream o(cfg, std::ios::trunc);
        o << "time: {dt: 1.0e-5, end: 0.001}\n"
             "species: [{name: pp, density: 650}]\n"
             "particles:\n  - {species: pp, placement: file, file: '"
          << atoms
          << "'}\n"
             "contact:\n  - {model: hertz, E: 1.0e7, nu: 0.3, restitution: 0.5}\n"
             "geometry:\n  - {model: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n";
    }
    try {
        fuzz::check(cfg);
    } catch (const Error&) {
    }
    return 0;
}
