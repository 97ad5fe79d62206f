#pragma once
// Checkpoint files (kernel-private): a StateMap stored as HDF5, one dataset per record under
// /state, written atomically (temporary file, fsync, rename, fsync of the folder).
#include <gmix/io/state.hpp>

#include <string>

namespace gmix {

/// Write map to path atomically. Throws Error (naming path and the system error) if anything
/// fails; the temporary file is removed and an existing file at path is left untouched.
void write_state_file(const std::string& path, const StateMap& map);
/// Read every record of a checkpoint file. Throws ConfigError if it cannot be read.
StateMap read_state_file(const std::string& path);

} // namespace gmix
