// box: a static rectangular container; each closed face is one wall element whose normal points
// into the box. Faces listed under 'open' are left out (e.g. an open top).
#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <array>

namespace {
using namespace gmix;

const std::array<const char*, 6> kFaces = {"x-", "x+", "y-", "y+", "z-", "z+"};

class Box final : public Geometry {
public:
    explicit Box(Params& p) {
        lo_ = p.get<Vec3>("min", any(), "lower corner (m)");
        hi_ = p.get<Vec3>("max", any(), "upper corner (m)");
        const auto open = p.get<std::vector<std::string>>(
            "open", {}, any(), "faces left out: any of x-, x+, y-, y+, z-, z+");
        if (p.describing()) return;
        if (!((hi_ - lo_).array() > 0).all()) p.fail("box max must exceed min in x, y and z");
        std::array<bool, 6> closed{true, true, true, true, true, true};
        for (const auto& f : open) {
            bool found = false;
            for (int k = 0; k < 6; ++k)
                if (f == kFaces[static_cast<std::size_t>(k)]) {
                    closed[static_cast<std::size_t>(k)] = false;
                    found = true;
                }
            if (!found)
                p.fail_key("open",
                           fmt::format("unknown face '{}': use x-, x+, y-, y+, z- or z+", f));
        }
        for (int k = 0; k < 6; ++k)
            if (closed[static_cast<std::size_t>(k)]) faces_.push_back(k);
    }
    Aabb bounds(Real) const override { return {lo_, hi_}; }
    int elements() const override { return static_cast<int>(faces_.size()); }
    std::string element_name(int e) const override {
        return kFaces[static_cast<std::size_t>(faces_[static_cast<std::size_t>(e)])];
    }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        for (std::size_t k = 0; k < s.n; ++k) {
            const int f = faces_[static_cast<std::size_t>(s.element[k])];
            const int axis = f / 2;
            const bool upper = f % 2;
            Vec3 n = Vec3::Zero();
            n[axis] = upper ? -1.0 : 1.0;
            h.distance[k] = upper ? hi_[axis] - s.x[k][axis] : s.x[k][axis] - lo_[axis];
            h.normal[k] = n;
            h.velocity[k].setZero();
        }
    }

private:
    Vec3 lo_, hi_;
    std::vector<int> faces_;
};
} // namespace

GMIX_PLUGIN("box", "0.1.0",
            GMIX_GEOMETRY(Box, "box", "static rectangular container, faces as inward walls"))
