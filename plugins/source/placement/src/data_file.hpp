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
    std::vector<std::size_t> lines; // the line of each atom's Atoms row
    std::vector<Vec3> positions, velocities, omegas;
    std::vector<Real> radii;
};

/// "Atoms" rows id type diameter density x y z [ix iy iz], "Velocities" rows id vx vy vz wx wy wz.
/// Every density must equal rho (kg/m^3). Only the atoms of atom type `type` are read (0: the
/// file must hold a single type). Speeds above kMaxDataSpeed (m/s, also |omega| r) are refused.
/// Throws ConfigError naming the file and line.
DataFileAtoms read_data_file(const std::string& path, Real rho, int type = 0);

/// No granular state moves faster than this (m/s): a larger speed in a data file is bad input.
inline constexpr Real kMaxDataSpeed = 1.0e3;

} // namespace gmix
