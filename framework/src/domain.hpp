#pragma once
// The scene's view of a distributed run (kernel-private): the processes a case is split over,
// each holding its owned particles followed by ghost copies of the particles of other processes
// within the neighbour search's reach. A serial run has none. Implemented over MPI in
// dist/domain.cpp (builds with -DGMIX_MPI=ON).
#include <gmix/core/exact_sum.hpp>
#include <gmix/data/contact_store.hpp>
#include <gmix/data/particle_store.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gmix {

class Domain {
public:
    virtual ~Domain() = default;
    /// The particles [0, owned()) of the store are this process's; the rest are ghosts.
    virtual std::size_t owned() const = 0;
    /// The rebuild decision of every process (0, 1 or 2, see ContactEngine::needs_rebuild),
    /// agreed: the largest, so that every process rebuilds at the steps the serial run does.
    virtual int agree(int rebuild) = 0;
    /// At a full rebuild, before the neighbour search: new owners by recursive coordinate
    /// bisection, the particles that change owner sent with every column, new ghosts, and the
    /// touching contacts' history rows sent to the new owners of their particles (by id).
    /// Rows appended to the store after its ghosts (inserted particles) are owned from here on.
    virtual void redistribute(ParticleStore& P, ContactStore& pp, ContactStore& pw, Real skin) = 0;
    /// Every step, after the drift: the ghosts' positions, velocities and spins from their
    /// owners.
    virtual void refresh_ghosts(ParticleStore& P) = 0;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// Every process's owned particles into G on the first process, in id order, every column
    /// (G takes P's columns); G is left empty elsewhere. Collective.
    virtual void gather(ParticleStore& P, ParticleStore& G) = 0;
    /// Every process's owned particles into A on every process, in id order, with their ids,
    /// positions and radii (A takes P's columns; the others are left zero): what an insertion
    /// tests its candidates against. Collective.
    virtual void gather_positions(ParticleStore& P, ParticleStore& A) = 0;
    /// The rows [from, A.size()) of A (particles an insertion appended to the store of
    /// gather_positions) appended to P on the first process, after its ghosts; they are owned
    /// from the next redistribution on (the insertion forces one: the store's size changed).
    virtual void take_inserted(ParticleStore& P, ParticleStore& A, std::size_t from) = 0;
    /// Every process's touching contacts, in the indices of G (every particle, as gather()
    /// leaves it on the first process), into gpp and gpw on the first process, sorted as a
    /// serial store (they take the history columns of pp and pw). Collective.
    virtual void gather_contacts(const ParticleStore& P, const ContactStore& pp,
                                 const ContactStore& pw, const ParticleStore& G, ContactStore& gpp,
                                 ContactStore& gpw) = 0;
    /// The integer columns named, from G on the first process (as gathered) into every
    /// process's particles, owned and ghosts, by id. Collective.
    virtual void scatter_columns(ParticleStore& P, const ParticleStore& G,
                                 const std::vector<std::string>& names) = 0;
    /// Reductions whose results do not depend on the process count: integer sums and maxima,
    /// floating-point maxima, exact sums (in place). Collective.
    virtual std::int64_t sum(std::int64_t v) = 0;
    virtual std::int64_t max(std::int64_t v) = 0;
    virtual Real max(Real v) = 0;
    virtual void sum(std::vector<ExactSum>& s) = 0;
    virtual void sum(std::vector<std::int64_t>& v) = 0;
    /// The lowest process where holds is true (-1: none). Collective.
    virtual int first(bool holds) = 0;
    /// The text of process root, on every process. Collective.
    virtual std::string broadcast(const std::string& s, int root) = 0;
    /// Statistics for the report: ghosts now, particles sent, messages and bytes so far.
    struct Traffic {
        std::int64_t ghosts = 0, migrated = 0, redistributions = 0, partitions = 0,
                     refresh_bytes = 0;
    };
    virtual Traffic traffic() const = 0;
};

/// This process's rank in MPI_COMM_WORLD once MPI is started (0 before, and in a serial build):
/// a continued distributed run restores the observers' state (their files) on the first
/// process only, the one that samples them.
int launched_rank();

/// The domain of MPI_COMM_WORLD for a scene whose every process holds all particles: keeps
/// every size-th particle (the first redistribution gives them their owners), or, with
/// on_first (a run continued from a checkpoint, whose contacts the first process keeps), all of
/// them on the first process and none elsewhere. stress_seed > 0 weights the bisection at random
/// at every redistribution, so that the cuts move and particles and contact history migrate at
/// every rebuild (tests). MPI builds only (else a ConfigError).
std::unique_ptr<Domain> make_domain(ParticleStore& P, std::uint64_t stress_seed, bool on_first);

} // namespace gmix
