#pragma once
// Reader of LAMMPS/LIGGGHTS data files of atom_style sphere (start states shared with other codes).
#include <gmix/core/types.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gmix {

/// The atoms of a data file in order of id.
struct DataFileAtoms {
    std::vector<std::int64_t> ids;
    std::vector<Vec3> positions, velocities, omegas;
    std::vector<Real> radii;
};

/// "Atoms" rows id type diameter density x y z [ix iy iz], "Velocities" rows id vx vy vz wx wy wz.
/// Every density must equal rho (kg/m^3). Throws ConfigError naming the file and line.
DataFileAtoms read_data_file(const std::string& path, Real rho);

} // namespace gmix
