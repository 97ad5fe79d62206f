#pragma once
// cycle_time: the cycle time of particles around the shaft by quadrant crossings.
#include "tracked.hpp"

namespace gmix::transport {

class CycleTime final : public CheckpointFields<CycleTime, CycleObserverBase> {
public:
    explicit CycleTime(Params& p) : CheckpointFields(p, "track_dt, at most blade period / 20") {
        hist_bins_ = p.get<int>("histogram_bins", 40, gt(0), "bins of the cycle-time histogram");
    }
    void finish(ResultSink& out) override {
        write_common(out);
        write_cycles(out);
        const CycleStats s = cycle_stats(cycles_);
        out.attr("", "cycles", static_cast<Real>(s.cycles));
        out.attr("", "particles_with_cycle", static_cast<Real>(s.particles_with_cycle));
        out.attr("", "mean", s.mean);
        out.attr("", "median", s.median);
        out.attr("", "sd", s.sd);
        out.attr("", "sigma_mean",
                 s.cycles > 1 ? s.sd / std::sqrt(static_cast<Real>(s.cycles)) : NAN);
        // histogram on [0, max duration]
        std::vector<Real> edges(static_cast<std::size_t>(hist_bins_) + 1, 0),
            counts(static_cast<std::size_t>(hist_bins_), 0);
        Real top = 0;
        for (const auto& c : cycles_) top = std::max(top, c.t_end - c.t_start);
        top = top > 0 ? top * (1 + 1e-9) : 1;
        for (std::size_t b = 0; b < edges.size(); ++b)
            edges[b] = top * static_cast<Real>(b) / hist_bins_;
        for (const auto& c : cycles_) {
            const auto b = static_cast<std::size_t>((c.t_end - c.t_start) / top * hist_bins_);
            counts[std::min(b, counts.size() - 1)] += 1;
        }
        out.write("histogram/edges", edges);
        out.write("histogram/counts", counts);
        out.attr("", "units",
                 std::string("mean, median, sd, sigma_mean: s (count-weighted: "
                             "every cycle counts once)"));
    }

private:
    int hist_bins_ = 40;
};

} // namespace gmix::transport
