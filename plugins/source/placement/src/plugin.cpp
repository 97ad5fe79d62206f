// The placement plugin: one particle source per placement: value.
#include "placement.hpp"

namespace {
struct RandomSource : gmix::PlacementSource {
    explicit RandomSource(gmix::Params& p) : PlacementSource(p, "random") {}
};
struct LatticeSource : gmix::PlacementSource {
    explicit LatticeSource(gmix::Params& p) : PlacementSource(p, "lattice") {}
};
struct ExplicitSource : gmix::PlacementSource {
    explicit ExplicitSource(gmix::Params& p) : PlacementSource(p, "explicit") {}
};
struct FileSource : gmix::PlacementSource {
    explicit FileSource(gmix::Params& p) : PlacementSource(p, "file") {}
};
} // namespace

GMIX_PLUGIN("placement", "1.0.0",
            GMIX_SOURCE(RandomSource, "random",
                        "random non-overlapping fill of a region at build time, or insertion in "
                        "batches during the run (insert:)"),
            GMIX_SOURCE(LatticeSource, "lattice", "simple cubic lattice in a region"),
            GMIX_SOURCE(ExplicitSource, "explicit", "particles at the given centres"),
            GMIX_SOURCE(FileSource, "file",
                        "the particles of a LAMMPS/LIGGGHTS data file (atom_style sphere)"))
