#pragma once
// A check for the MPI tests: passes when it holds on every rank; a rank where it fails says so.
#include <mpi.h>

#include <cstdio>
#include <string>

namespace mpitest {
inline int failures = 0, passes = 0;
inline void expect(bool ok, const std::string& what, int rank) {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (all) {
        ++passes;
        return;
    }
    ++failures;
    if (!ok) std::printf("FAILED (rank %d): %s\n", rank, what.c_str());
}
} // namespace mpitest
