#pragma once
// ContactStore: the candidate contacts of one family (particle-particle or particle-geometry),
// built by the neighbour search, with persistent history columns that exist only for the
// declared HistorySpecs. History lives while the contact overlaps: it is zeroed at the first step
// with overlap <= 0 and carried over (by key) on every neighbour rebuild.
#include <gmix/contact/batch.hpp>
#include <gmix/core/types.hpp>
#include <gmix/io/state.hpp>

#include <string>
#include <vector>

namespace gmix {

struct HistorySpec {
    std::string name;  // e.g. "tangential_spring"
    int width = 3;     // number of Reals per contact
    std::string owner; // component
};

class GMIX_API ContactStore {
public:
    /// Key: particle-particle (index_i << 32 | id_j), i the particle with the smaller id (the
    /// orientation of the pair, and of its history, follows the ids), so that the candidates of
    /// one particle are in the id order of its partners; particle-geometry
    /// (geometry << 56 | element << 32 | index_i). Storage indices change only when the particles
    /// are sorted, and renumber() then maps every key.
    std::vector<std::uint64_t> key;
    std::vector<Index> i, j;            // particle indices (j = geometry index for walls)
    std::vector<Index> element;         // wall element (walls only)
    std::vector<std::uint8_t> touching; // overlapped at the last evaluation

    /// The key of the pair of particle index i and the partner of id id_j (ids below 2^32).
    static std::uint64_t pair_key(Index i, std::int64_t id_j) {
        return (static_cast<std::uint64_t>(i) << 32) |
               (static_cast<std::uint64_t>(id_j) & std::uint64_t{0xffffffff});
    }
    void set_specs(const std::vector<HistorySpec>& specs);
    const std::vector<HistorySpec>& specs() const { return specs_; }
    std::size_t size() const { return key.size(); }
    Real* history(int h) { return hist_[h].data(); }
    const Real* history(int h) const { return hist_[h].data(); }
    int width(int h) const { return specs_[h].width; }
    std::size_t bytes_per_contact() const;

    /// Replace the candidate list by (sorted) new entries and carry history over by key from the
    /// entries that were touching. The new_* vectors are swapped in (no copy).
    void replace(std::vector<std::uint64_t>& new_key, std::vector<Index>& new_i,
                 std::vector<Index>& new_j, std::vector<Index>& new_element);
    /// The particles were permuted (new index = new_of_old[old index]): map i (and j for
    /// particle pairs), rebuild the keys and restore the key order, history rows included.
    void renumber(const std::vector<Index>& new_of_old, bool walls);
    /// n entries, every column zeroed (element -1 for particle pairs): for a caller that then fills
    /// the candidates and their history itself (a distributed run, after migration), sorted by key.
    void reset(std::size_t n, bool walls);
    /// Zero the history of contact c (contact ended).
    void clear_history(std::size_t c);
    /// Checkpoint: candidates, touching flags and every history column (by name).
    void save(StateWriter& w) const;
    void load(const StateReader& r);

private:
    std::vector<HistorySpec> specs_;
    std::vector<std::vector<Real>> hist_;
    std::vector<std::vector<Real>> scratch_;
    std::vector<std::uint64_t> old_key_;
    std::vector<Index> old_i_, old_j_, old_e_;
    std::vector<std::uint8_t> old_touch_;
    std::vector<std::size_t> perm_;
};

} // namespace gmix
