// The distributed run's domain over MPI (see domain.hpp): owners by recursive coordinate
// bisection at every full neighbour rebuild, migration of particles with every column and of the
// touching contacts' history by particle id, ghosts within the search's reach, refreshed every
// step. What a process computes on its owned particles does not depend on which of their
// partners are ghosts (a contact is a pure function of both particles and its history, and each
// particle sums its contacts in the id order of its partners), so the owned particles follow the
// serial run bit for bit.
#include "../domain.hpp"

#include <gmix/scene/scene.hpp>

#include "comm.hpp"
#include "exchange.hpp"
#include "rcb.hpp"
#include "rows.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>

namespace gmix {
namespace {

/// The touching contacts of a store as rows: three integers (pairs: id_i, id_j, 0; walls: id_i,
/// geometry, element), the touching flag, then every history column's values.
struct ContactRows {
    std::size_t B = 0, n = 0; // bytes per row, rows
    std::vector<unsigned char> buf;
    std::vector<std::vector<int>> to;
    static constexpr std::size_t kHead = 4 * sizeof(std::int64_t);

    /// Empty, for the contacts of s (the memory is kept between redistributions).
    void reset(const ContactStore& s) {
        B = kHead;
        for (std::size_t h = 0; h < s.specs().size(); ++h)
            B += static_cast<std::size_t>(s.width(static_cast<int>(h))) * sizeof(Real);
        n = 0;
    }
    /// Contact c to processes d0 and d1 (-1: none; the same one once).
    void add(const ContactStore& s, std::size_t c, const std::int64_t head[3], int d0, int d1) {
        buf.resize((n + 1) * B);
        unsigned char* row = buf.data() + n * B;
        const std::int64_t h4[4] = {head[0], head[1], head[2], s.touching[c]};
        std::memcpy(row, h4, kHead);
        std::size_t off = kHead;
        for (std::size_t h = 0; h < s.specs().size(); ++h) {
            const auto w = static_cast<std::size_t>(s.width(static_cast<int>(h)));
            std::memcpy(row + off, s.history(static_cast<int>(h)) + c * w, w * sizeof(Real));
            off += w * sizeof(Real);
        }
        if (to.size() <= n) to.resize(n + 1);
        auto& d = to[n++];
        d.clear();
        if (d0 >= 0) d.push_back(d0);
        if (d1 >= 0 && d1 != d0) d.push_back(d1);
    }
};

/// Rows received: sorted by their three integers, duplicates (a pair sent by the old owners of
/// both its particles: the same bits) dropped.
std::vector<const unsigned char*> unique_rows(const std::vector<unsigned char>& got,
                                              std::size_t B) {
    std::vector<const unsigned char*> r;
    for (std::size_t k = 0; k + B <= got.size(); k += B) r.push_back(got.data() + k);
    auto head = [](const unsigned char* a, int q) {
        std::int64_t v;
        std::memcpy(&v, a + q * sizeof(std::int64_t), sizeof v);
        return v;
    };
    std::sort(r.begin(), r.end(), [&](const unsigned char* a, const unsigned char* b) {
        for (int q = 0; q < 3; ++q)
            if (head(a, q) != head(b, q)) return head(a, q) < head(b, q);
        return false;
    });
    r.erase(std::unique(r.begin(), r.end(),
                        [&](const unsigned char* a, const unsigned char* b) {
                            return std::memcmp(a, b, 3 * sizeof(std::int64_t)) == 0;
                        }),
            r.end());
    return r;
}

/// The touching contacts of pp and pw as rows (pairs: id_i, id_j; walls: id, geometry,
/// element), each pair to dest(i) and dest(j), each wall contact to dest(i) (-1: nowhere).
template <class Dest>
void touching_rows(const ParticleStore& P, const ContactStore& pp, const ContactStore& pw,
                   ContactRows& pr, ContactRows& wr, Dest dest) {
    for (std::size_t c = 0; c < pp.size(); ++c) {
        if (!pp.touching[c]) continue;
        const auto i = static_cast<std::size_t>(pp.i[c]), j = static_cast<std::size_t>(pp.j[c]);
        const std::int64_t head[3] = {P.id[i], P.id[j], 0};
        pr.add(pp, c, head, dest(i), dest(j));
    }
    for (std::size_t c = 0; c < pw.size(); ++c) {
        if (!pw.touching[c]) continue;
        const auto i = static_cast<std::size_t>(pw.i[c]);
        const std::int64_t head[3] = {P.id[i], pw.j[c], pw.element[c]};
        wr.add(pw, c, head, dest(i), -1);
    }
}

class MpiDomain final : public Domain {
public:
    MpiDomain(ParticleStore& P, std::uint64_t seed, bool on_first)
        : rcb_(comm_), rng_(seed), stress_(seed > 0) {
        std::vector<Index> keep;
        for (std::size_t k = 0; k < P.size(); ++k)
            if (on_first
                    ? comm_.rank() == 0
                    : static_cast<int>(k % static_cast<std::size_t>(comm_.size())) == comm_.rank())
                keep.push_back(static_cast<Index>(k));
        P.permute(keep);
        owned_ = P.size();
        // no ghosts until the first redistribution (a scene that starts empty and inserts)
        const auto R = static_cast<std::size_t>(comm_.size());
        send_.assign(R, {});
        scount_.assign(R, 0);
        rcount_.assign(R, 0);
        sdisp_.assign(R, 0);
        rdisp_.assign(R, 0);
    }
    std::size_t owned() const override { return owned_; }
    int agree(int rebuild) override { return static_cast<int>(comm_.max(std::int64_t{rebuild})); }
    void redistribute(ParticleStore& P, ContactStore& pp, ContactStore& pw, Real skin) override;
    void refresh_ghosts(ParticleStore& P) override;
    Traffic traffic() const override { return tr_; }
    int rank() const override { return comm_.rank(); }
    int size() const override { return comm_.size(); }
    void gather(ParticleStore& P, ParticleStore& G) override;
    void gather_positions(ParticleStore& P, ParticleStore& A) override;
    void take_inserted(ParticleStore& P, ParticleStore& A, std::size_t from) override;
    void gather_contacts(const ParticleStore& P, const ContactStore& pp, const ContactStore& pw,
                         const ParticleStore& G, ContactStore& gpp, ContactStore& gpw) override;
    void scatter_columns(ParticleStore& P, const ParticleStore& G,
                         const std::vector<std::string>& names) override;
    std::int64_t sum(std::int64_t v) override { return comm_.sum(v); }
    std::int64_t max(std::int64_t v) override { return comm_.max(v); }
    Real max(Real v) override { return comm_.max(v); }
    void sum(std::vector<ExactSum>& s) override {
        for (ExactSum& e : s) e = ExactSum::from_limbs(comm_.sum_limbs(e.limbs()));
    }
    std::string broadcast(const std::string& s, int root) override;
    void sum(std::vector<std::int64_t>& v) override {
        MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_INT64_T, MPI_SUM,
                      comm_.native());
    }
    int first(bool holds) override {
        const int mine = holds ? comm_.rank() : comm_.size();
        int r = 0;
        MPI_Allreduce(&mine, &r, 1, MPI_INT, MPI_MIN, comm_.native());
        return r < comm_.size() ? r : -1;
    }

private:
    struct Kin {
        Vec3 x, v, w;
    };
    dist::Comm comm_;
    dist::Rcb rcb_;
    std::mt19937_64 rng_;
    bool stress_ = false;
    static constexpr Real kRebalance = 1.1;
    dist::Partition kept_; // the cuts of the last bisection
    std::size_t owned_ = 0;
    std::size_t ghosts_ = 0; // the ghost rows after the owned ones (inserted rows follow them)
    std::vector<std::vector<Index>> send_; // per process: the owned particles it holds as ghosts
    std::vector<int> scount_, sdisp_, rcount_, rdisp_;
    std::vector<Kin> sbuf_, rbuf_;
    // scratch of the redistributions (kept: a warm one allocates little and faults no pages in)
    ContactRows pr_, wr_;
    std::vector<std::vector<int>> to_;
    std::vector<Index> idx_;
    std::vector<unsigned char> pk_, sb_, got_;
    Traffic tr_;

    dist::Partition partition(const ParticleStore& P, const ContactStore& pp);
    void collect(const ParticleStore& P, const ContactStore& pp, const ContactStore& pw,
                 const dist::Partition& p, ContactRows& pr, ContactRows& wr) const;
    void ghosts(ParticleStore& P, const dist::Partition& p, Real skin);
    void adopt_inserted(ParticleStore& P, ContactStore& pp, ContactStore& pw);
    void restore(const ParticleStore& P, ContactStore& s, const std::vector<unsigned char>& got,
                 std::size_t B, bool walls) const;
};

dist::Partition MpiDomain::partition(const ParticleStore& P, const ContactStore& pp) {
    // weights: 1 + the touching contacts of each owned particle (the work it brings)
    std::vector<std::int64_t> ids(P.id.begin(), P.id.begin() + static_cast<std::ptrdiff_t>(owned_));
    std::vector<Vec3> x(P.x.begin(), P.x.begin() + static_cast<std::ptrdiff_t>(owned_));
    std::vector<Real> w(owned_, 1.0);
    for (std::size_t c = 0; c < pp.size(); ++c) {
        if (!pp.touching[c]) continue;
        for (Index a : {pp.i[c], pp.j[c]})
            if (static_cast<std::size_t>(a) < owned_) w[static_cast<std::size_t>(a)] += 1;
    }
    if (stress_) {
        std::uniform_real_distribution<Real> u(1, 20);
        for (Real& v : w) v = u(rng_);
    }
    // the kept cuts while the work stays balanced (particles move a little between rebuilds:
    // only those that crossed a cut migrate); a new bisection when the busiest process has
    // kRebalance times the mean work, and at every rebuild in the stress test
    ExactSum mine;
    for (Real v : w) mine.add(v);
    const Real total = comm_.sum(mine), busiest = comm_.max(mine.value());
    const bool balanced = busiest <= kRebalance * total / comm_.size();
    if (kept_.boxes.empty() || stress_ || !balanced) {
        kept_ = rcb_.partition(ids, x, w);
        ++tr_.partitions;
        return kept_;
    }
    dist::Partition p = kept_;
    p.owner.resize(owned_);
    for (std::size_t k = 0; k < owned_; ++k) p.owner[k] = kept_.owner_of(P.x[k]);
    return p;
}

void MpiDomain::collect(const ParticleStore& P, const ContactStore& pp, const ContactStore& pw,
                        const dist::Partition& p, ContactRows& pr, ContactRows& wr) const {
    // each touching pair to the new owners of its particles that this process owns (the old
    // owner of the other particle sends it to that one's new owner); each wall contact to the
    // new owner of its particle
    auto owner = [&](std::size_t a) { return a < owned_ ? p.owner[a] : -1; };
    touching_rows(P, pp, pw, pr, wr, owner);
}

void MpiDomain::ghosts(ParticleStore& P, const dist::Partition& p, Real skin) {
    Real rmax = 0;
    for (std::size_t k = 0; k < owned_; ++k) rmax = std::max(rmax, P.radius[k]);
    rmax = comm_.max(rmax);
    const auto R = static_cast<std::size_t>(comm_.size());
    send_.assign(R, {});
    // the rows of the particles some process needs as ghosts, to those processes
    idx_.clear();
    std::size_t m = 0;
    for (std::size_t k = 0; k < owned_; ++k) {
        if (to_.size() <= m) to_.resize(m + 1);
        to_[m] = dist::halo_ranks(p, P.x[k], P.radius[k] + rmax + skin, comm_.rank());
        if (to_[m].empty()) continue;
        for (int q : to_[m]) send_[static_cast<std::size_t>(q)].push_back(static_cast<Index>(k));
        idx_.push_back(static_cast<Index>(k));
        ++m;
    }
    const std::size_t B = dist::row_bytes(P);
    dist::pack_rows(P, idx_, pk_);
    dist::exchange_bytes(comm_, pk_, B, to_, m, sb_, got_);
    dist::append_rows(P, got_);
    // the counts of every step's refresh (the same ghosts, in the same order, until the next
    // redistribution)
    scount_.assign(R, 0);
    rcount_.assign(R, 0);
    sdisp_.assign(R, 0);
    rdisp_.assign(R, 0);
    for (std::size_t q = 0; q < R; ++q)
        scount_[q] = static_cast<int>(send_[q].size() * sizeof(Kin));
    MPI_Alltoall(scount_.data(), 1, MPI_INT, rcount_.data(), 1, MPI_INT, comm_.native());
    for (std::size_t q = 1; q < R; ++q) {
        sdisp_[q] = sdisp_[q - 1] + scount_[q - 1];
        rdisp_[q] = rdisp_[q - 1] + rcount_[q - 1];
    }
    ghosts_ = P.size() - owned_;
    tr_.ghosts = static_cast<std::int64_t>(ghosts_);
}

void MpiDomain::adopt_inserted(ParticleStore& P, ContactStore& pp, ContactStore& pw) {
    // rows appended after the ghosts move to the end of the owned ones (no contact refers to
    // them yet; the contacts of the ghosts are renumbered)
    const std::size_t n = P.size(), end = owned_ + ghosts_;
    if (n == end) return;
    std::vector<Index> order, new_of_old(n);
    order.reserve(n);
    for (std::size_t k = 0; k < owned_; ++k) order.push_back(static_cast<Index>(k));
    for (std::size_t k = end; k < n; ++k) order.push_back(static_cast<Index>(k));
    for (std::size_t k = owned_; k < end; ++k) order.push_back(static_cast<Index>(k));
    for (std::size_t k = 0; k < n; ++k)
        new_of_old[static_cast<std::size_t>(order[k])] = static_cast<Index>(k);
    P.permute(order);
    pp.renumber(new_of_old, false);
    pw.renumber(new_of_old, true);
    owned_ += n - end;
}

void MpiDomain::restore(const ParticleStore& P, ContactStore& s,
                        const std::vector<unsigned char>& got, std::size_t B, bool walls) const {
    // the local index of every id held here
    std::vector<std::pair<std::int64_t, Index>> at(P.size());
    for (std::size_t k = 0; k < P.size(); ++k) at[k] = {P.id[k], static_cast<Index>(k)};
    std::sort(at.begin(), at.end());
    auto index_of = [&](std::int64_t id) {
        auto it = std::lower_bound(at.begin(), at.end(), std::make_pair(id, Index{-1}));
        if (it == at.end() || it->first != id)
            throw std::runtime_error("distributed run: the history of a contact arrived without "
                                     "its particle (a bug in the halo)");
        return it->second;
    };
    struct Entry {
        std::uint64_t key;
        Index i, j, e;
        const unsigned char* row;
    };
    std::vector<Entry> es;
    for (const unsigned char* row : unique_rows(got, B)) {
        std::int64_t h[4];
        std::memcpy(h, row, sizeof h);
        const Index i = index_of(h[0]);
        if (walls)
            es.push_back({(static_cast<std::uint64_t>(h[1]) << 56) |
                              (static_cast<std::uint64_t>(h[2]) << 32) |
                              static_cast<std::uint64_t>(i),
                          i, static_cast<Index>(h[1]), static_cast<Index>(h[2]), row});
        else
            es.push_back({ContactStore::pair_key(i, h[1]), i, index_of(h[1]), Index{-1}, row});
    }
    std::sort(es.begin(), es.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
    s.reset(es.size(), walls);
    for (std::size_t c = 0; c < es.size(); ++c) {
        s.key[c] = es[c].key;
        s.i[c] = es[c].i;
        s.j[c] = es[c].j;
        s.element[c] = es[c].e;
        std::int64_t flag;
        std::memcpy(&flag, es[c].row + 3 * sizeof(std::int64_t), sizeof flag);
        s.touching[c] = static_cast<std::uint8_t>(flag);
        std::size_t off = ContactRows::kHead;
        for (std::size_t h = 0; h < s.specs().size(); ++h) {
            const auto w = static_cast<std::size_t>(s.width(static_cast<int>(h)));
            std::memcpy(s.history(static_cast<int>(h)) + c * w, es[c].row + off, w * sizeof(Real));
            off += w * sizeof(Real);
        }
    }
}

void MpiDomain::redistribute(ParticleStore& P, ContactStore& pp, ContactStore& pw, Real skin) {
    adopt_inserted(P, pp, pw);
    const dist::Partition p = partition(P, pp);
    pr_.reset(pp);
    wr_.reset(pw);
    collect(P, pp, pw, p, pr_, wr_);
    // the owned particles to their new owners; the ghosts are dropped
    idx_.resize(owned_);
    if (to_.size() < owned_) to_.resize(owned_);
    for (std::size_t k = 0; k < owned_; ++k) {
        to_[k].assign(1, p.owner[k]);
        idx_[k] = static_cast<Index>(k);
        tr_.migrated += p.owner[k] != comm_.rank();
    }
    const std::size_t B = dist::row_bytes(P);
    dist::pack_rows(P, idx_, pk_);
    dist::exchange_bytes(comm_, pk_, B, to_, owned_, sb_, got_);
    P.resize(0);
    dist::append_rows(P, got_);
    owned_ = P.size();
    ghosts(P, p, skin);
    dist::exchange_bytes(comm_, pr_.buf, pr_.B, pr_.to, pr_.n, sb_, got_);
    restore(P, pp, got_, pr_.B, false);
    dist::exchange_bytes(comm_, wr_.buf, wr_.B, wr_.to, wr_.n, sb_, got_);
    restore(P, pw, got_, wr_.B, true);
    ++tr_.redistributions;
}

void MpiDomain::refresh_ghosts(ParticleStore& P) {
    const auto R = static_cast<std::size_t>(comm_.size());
    sbuf_.clear();
    const bool rot = P.has_rotation();
    for (std::size_t q = 0; q < R; ++q)
        for (Index k : send_[q]) {
            const auto a = static_cast<std::size_t>(k);
            sbuf_.push_back({P.x[a], P.v[a], rot ? P.omega[a] : Vec3::Zero()});
        }
    rbuf_.resize(ghosts_);
    MPI_Alltoallv(sbuf_.data(), scount_.data(), sdisp_.data(), MPI_BYTE, rbuf_.data(),
                  rcount_.data(), rdisp_.data(), MPI_BYTE, comm_.native());
    for (std::size_t g = 0; g < rbuf_.size(); ++g) {
        const std::size_t a = owned_ + g;
        P.x[a] = rbuf_[g].x;
        P.v[a] = rbuf_[g].v;
        if (rot) P.omega[a] = rbuf_[g].w;
    }
    tr_.refresh_bytes += static_cast<std::int64_t>(sbuf_.size() * sizeof(Kin));
}

void MpiDomain::gather(ParticleStore& P, ParticleStore& G) {
    std::vector<Index> mine(owned_);
    for (std::size_t k = 0; k < owned_; ++k) mine[k] = static_cast<Index>(k);
    const std::vector<unsigned char> rows = dist::pack_rows(P, mine);
    const auto R = static_cast<std::size_t>(comm_.size());
    int bytes = static_cast<int>(rows.size());
    std::vector<int> count(R, 0), disp(R, 0);
    MPI_Gather(&bytes, 1, MPI_INT, count.data(), 1, MPI_INT, 0, comm_.native());
    for (std::size_t q = 1; q < R; ++q) disp[q] = disp[q - 1] + count[q - 1];
    std::vector<unsigned char> all(
        comm_.rank() == 0 ? static_cast<std::size_t>(disp[R - 1] + count[R - 1]) : 0);
    MPI_Gatherv(rows.data(), bytes, MPI_BYTE, all.data(), count.data(), disp.data(), MPI_BYTE, 0,
                comm_.native());
    G = P; // the same columns
    G.resize(0);
    if (comm_.rank() != 0) return;
    dist::append_rows(G, all);
    std::vector<Index> order;
    G.id_order(order);
    G.permute(order);
}

namespace {
/// Whether A holds the columns of P (then pack_rows of one fits append_rows of the other).
bool same_columns(const ParticleStore& A, const ParticleStore& P) {
    if (A.has_rotation() != P.has_rotation() || A.columns().size() != P.columns().size())
        return false;
    auto a = A.columns().begin();
    for (const auto& [name, col] : P.columns()) {
        if (a->first != name || a->second.type != col.type) return false;
        ++a;
    }
    return true;
}
} // namespace

void MpiDomain::gather_positions(ParticleStore& P, ParticleStore& A) {
    struct Row {
        std::int64_t id;
        Real x[3], r;
    };
    std::vector<Row> mine(owned_);
    for (std::size_t k = 0; k < owned_; ++k)
        mine[k] = {P.id[k], {P.x[k].x(), P.x[k].y(), P.x[k].z()}, P.radius[k]};
    const auto R = static_cast<std::size_t>(comm_.size());
    int bytes = static_cast<int>(mine.size() * sizeof(Row));
    std::vector<int> count(R, 0), disp(R, 0);
    MPI_Allgather(&bytes, 1, MPI_INT, count.data(), 1, MPI_INT, comm_.native());
    for (std::size_t q = 1; q < R; ++q) disp[q] = disp[q - 1] + count[q - 1];
    std::vector<Row> all(static_cast<std::size_t>(disp[R - 1] + count[R - 1]) / sizeof(Row));
    MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), count.data(), disp.data(), MPI_BYTE,
                   comm_.native());
    std::sort(all.begin(), all.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
    if (!same_columns(A, P)) {
        A = P; // the same columns
    }
    A.resize(0);
    A.resize(all.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
        A.id[k] = all[k].id;
        A.x[k] = Vec3(all[k].x[0], all[k].x[1], all[k].x[2]);
        A.radius[k] = all[k].r;
    }
}

void MpiDomain::take_inserted(ParticleStore& P, ParticleStore& A, std::size_t from) {
    if (comm_.rank() != 0 || A.size() <= from) return;
    idx_.resize(A.size() - from);
    for (std::size_t k = from; k < A.size(); ++k) idx_[k - from] = static_cast<Index>(k);
    dist::pack_rows(A, idx_, pk_);
    dist::append_rows(P, pk_);
}

void MpiDomain::scatter_columns(ParticleStore& P, const ParticleStore& G,
                                const std::vector<std::string>& names) {
    // the ids and the columns in id order, from the first process
    std::int64_t n = static_cast<std::int64_t>(G.size());
    MPI_Bcast(&n, 1, MPI_INT64_T, 0, comm_.native());
    const auto N = static_cast<std::size_t>(n);
    std::vector<std::int64_t> buf((1 + names.size()) * N);
    if (comm_.rank() == 0) {
        std::copy(G.id.begin(), G.id.end(), buf.begin());
        for (std::size_t c = 0; c < names.size(); ++c) {
            const ExtraColumn* col = G.column(names[c]);
            if (!col || col->type != ColumnType::integer)
                throw std::runtime_error("distributed run: '" + names[c] +
                                         "' is not an integer particle column");
            std::copy(col->integer.begin(), col->integer.end(),
                      buf.begin() + static_cast<std::ptrdiff_t>((1 + c) * N));
        }
    }
    MPI_Bcast(buf.data(), static_cast<int>(buf.size()), MPI_INT64_T, 0, comm_.native());
    const auto ids = buf.begin(), ids_end = buf.begin() + static_cast<std::ptrdiff_t>(N);
    for (std::size_t c = 0; c < names.size(); ++c) {
        ExtraColumn* col = P.column(names[c]);
        for (std::size_t a = 0; a < P.size(); ++a) {
            const auto it = std::lower_bound(ids, ids_end, P.id[a]);
            if (it == ids_end || *it != P.id[a])
                throw std::runtime_error("distributed run: a particle is missing from the "
                                         "gathered columns");
            col->integer[a] = buf[(1 + c) * N + static_cast<std::size_t>(it - ids)];
        }
    }
}

std::string MpiDomain::broadcast(const std::string& s, int root) {
    std::int64_t n = static_cast<std::int64_t>(s.size());
    MPI_Bcast(&n, 1, MPI_INT64_T, root, comm_.native());
    std::string r = comm_.rank() == root ? s : std::string(static_cast<std::size_t>(n), '\0');
    MPI_Bcast(r.data(), static_cast<int>(n), MPI_CHAR, root, comm_.native());
    return r;
}

} // namespace

int launched_rank() {
    int on = 0;
    MPI_Initialized(&on);
    if (!on) return 0;
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

namespace processes {
namespace {
bool started = false;
}
bool available() {
    return true;
}
void start() {
    int on = 0;
    MPI_Initialized(&on);
    if (on) return;
    int provided = 0; // threads inside a process; MPI called from its main thread only
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    started = true;
}
void stop() {
    int done = 0;
    MPI_Finalized(&done);
    if (started && !done) MPI_Finalize();
}
void abort(int code) {
    int on = 0;
    MPI_Initialized(&on);
    if (on) MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
}
} // namespace processes

void MpiDomain::gather_contacts(const ParticleStore& P, const ContactStore& pp,
                                const ContactStore& pw, const ParticleStore& G, ContactStore& gpp,
                                ContactStore& gpw) {
    // every touching contact to the first process (a pair across a cut is held by both of its
    // processes, with the same bits: restore keeps one)
    pr_.reset(pp);
    wr_.reset(pw);
    touching_rows(P, pp, pw, pr_, wr_, [](std::size_t) { return 0; });
    dist::exchange_bytes(comm_, pr_.buf, pr_.B, pr_.to, pr_.n, sb_, got_);
    if (comm_.rank() == 0) restore(G, gpp, got_, pr_.B, false);
    dist::exchange_bytes(comm_, wr_.buf, wr_.B, wr_.to, wr_.n, sb_, got_);
    if (comm_.rank() == 0) restore(G, gpw, got_, wr_.B, true);
}

std::unique_ptr<Domain> make_domain(ParticleStore& P, std::uint64_t stress_seed, bool on_first) {
    return std::make_unique<MpiDomain>(P, stress_seed, on_first);
}

} // namespace gmix
