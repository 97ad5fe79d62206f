// Recursive coordinate bisection by Zoltan (see rcb.hpp).
#include "rcb.hpp"

#include <fmt/format.h>
#include <zoltan.h>

#include <limits>
#include <stdexcept>

namespace gmix::dist {

struct RcbCallbacks {
    static int num_obj(void* d, int* err) {
        *err = ZOLTAN_OK;
        return static_cast<int>(static_cast<Rcb*>(d)->id_->size());
    }
    static void obj_list(void* d, int, int, ZOLTAN_ID_PTR gid, ZOLTAN_ID_PTR lid, int wdim,
                         float* w, int* err) {
        const Rcb& r = *static_cast<Rcb*>(d);
        for (std::size_t k = 0; k < r.id_->size(); ++k) {
            gid[k] = static_cast<ZOLTAN_ID_TYPE>((*r.id_)[k]);
            lid[k] = static_cast<ZOLTAN_ID_TYPE>(k);
            if (wdim > 0) w[k] = static_cast<float>((*r.w_)[k]);
        }
        *err = ZOLTAN_OK;
    }
    static int num_geom(void*, int* err) {
        *err = ZOLTAN_OK;
        return 3;
    }
    static void geom_multi(void* d, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lid, int dim,
                           double* xyz, int* err) {
        const Rcb& r = *static_cast<Rcb*>(d);
        for (int k = 0; k < n; ++k) {
            const Vec3& x = (*r.x_)[lid[k]];
            for (int c = 0; c < dim; ++c) xyz[k * dim + c] = x[c];
        }
        *err = ZOLTAN_OK;
    }
};

namespace {
void check(int rc, const char* what) {
    if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN)
        throw std::runtime_error(fmt::format("Zoltan: {} failed (code {})", what, rc));
}
} // namespace

Rcb::Rcb(const Comm& c) : comm_(c) {
    float version = 0;
    check(Zoltan_Initialize(0, nullptr, &version), "Zoltan_Initialize");
    zz_ = Zoltan_Create(c.native());
    if (!zz_) throw std::runtime_error("Zoltan: Zoltan_Create failed");
    const std::pair<const char*, const char*> params[] = {
        {"DEBUG_LEVEL", "0"}, // first: Zoltan reports the other settings at its default level
        {"LB_METHOD", "RCB"},      {"NUM_GID_ENTRIES", "1"},  {"NUM_LID_ENTRIES", "1"},
        {"OBJ_WEIGHT_DIM", "1"},   {"RETURN_LISTS", "PARTS"}, {"KEEP_CUTS", "1"},
        {"RCB_OUTPUT_LEVEL", "0"}, {"AVERAGE_CUTS", "1"},     {"IMBALANCE_TOL", "1.05"}};
    for (const auto& [k, v] : params) check(Zoltan_Set_Param(zz_, k, v), k);
    Zoltan_Set_Num_Obj_Fn(zz_, &RcbCallbacks::num_obj, this);
    Zoltan_Set_Obj_List_Fn(zz_, &RcbCallbacks::obj_list, this);
    Zoltan_Set_Num_Geom_Fn(zz_, &RcbCallbacks::num_geom, this);
    Zoltan_Set_Geom_Multi_Fn(zz_, &RcbCallbacks::geom_multi, this);
}

Rcb::~Rcb() {
    if (zz_) Zoltan_Destroy(&zz_);
}

Partition Rcb::partition(const std::vector<std::int64_t>& id, const std::vector<Vec3>& x,
                         const std::vector<Real>& weight) {
    id_ = &id;
    x_ = &x;
    w_ = &weight;
    int changes = 0, ngid = 0, nlid = 0, nimp = 0, nexp = 0;
    ZOLTAN_ID_PTR igid = nullptr, ilid = nullptr, egid = nullptr, elid = nullptr;
    int *iproc = nullptr, *ipart = nullptr, *eproc = nullptr, *epart = nullptr;
    check(Zoltan_LB_Partition(zz_, &changes, &ngid, &nlid, &nimp, &igid, &ilid, &iproc, &ipart,
                              &nexp, &egid, &elid, &eproc, &epart),
          "Zoltan_LB_Partition");
    Partition p;
    // RETURN_LISTS PARTS: the export list names the part of every local object
    p.owner.assign(id.size(), comm_.rank());
    for (int k = 0; k < nexp; ++k) p.owner[elid[k]] = epart[k];
    Zoltan_LB_Free_Part(&igid, &ilid, &iproc, &ipart);
    Zoltan_LB_Free_Part(&egid, &elid, &eproc, &epart);
    p.boxes.resize(static_cast<std::size_t>(comm_.size()));
    if (comm_.size() == 1) { // one part: Zoltan cuts nothing, its box is everything
        p.boxes[0].lo = Vec3::Constant(-kInf);
        p.boxes[0].hi = Vec3::Constant(kInf);
    }
    for (int r = 0; r < comm_.size() && comm_.size() > 1; ++r) {
        int nd = 0;
        double lo[3], hi[3];
        check(Zoltan_RCB_Box(zz_, r, &nd, &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2]),
              "Zoltan_RCB_Box");
        for (int c = 0; c < 3; ++c) {
            // Zoltan marks an unbounded side with +-DBL_MAX
            p.boxes[static_cast<std::size_t>(r)].lo[c] =
                lo[c] <= -std::numeric_limits<double>::max() ? -kInf : lo[c];
            p.boxes[static_cast<std::size_t>(r)].hi[c] =
                hi[c] >= std::numeric_limits<double>::max() ? kInf : hi[c];
        }
    }
    id_ = nullptr;
    x_ = nullptr;
    w_ = nullptr;
    return p;
}

int Partition::owner_of(const Vec3& x) const {
    // half-open boxes [lo, hi): a point on a cut belongs to the upper side
    for (std::size_t r = 0; r < boxes.size(); ++r) {
        const Aabb& b = boxes[r];
        if ((x.array() >= b.lo.array()).all() && (x.array() < b.hi.array()).all())
            return static_cast<int>(r);
    }
    return -1;
}

} // namespace gmix::dist
