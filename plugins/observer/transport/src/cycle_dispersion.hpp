#pragma once
// cycle_dispersion: the axial dispersion per circulation cycle.
#include "tracked.hpp"

namespace gmix::transport {

class CycleDispersionObs final : public CheckpointFields<CycleDispersionObs, CycleObserverBase> {
public:
    explicit CycleDispersionObs(Params& p) : CheckpointFields(p, "track_dt") {}
    void finish(ResultSink& out) override {
        write_common(out);
        write_cycles(out);
        const CycleDispersion d = cycle_dispersion(cycles_);
        out.attr("", "cycles", static_cast<Real>(d.cycles));
        out.attr("", "mean_dz", d.mean_dz);
        out.attr("", "Dc", d.Dc);
        out.attr("", "sigma_Dc", d.sigma_Dc);
        out.attr("", "mean_cycle_time", d.mean_cycle_time);
        out.attr("", "D", d.D_si);
        out.attr("", "sigma_D", d.sigma_D_si);
        out.attr("", "units",
                 std::string("Dc, sigma_Dc: m^2/cycle; D, sigma_D: m^2/s (Dc / mean "
                             "cycle time); mean_dz: m; mean_cycle_time: s"));
    }
};

} // namespace gmix::transport
