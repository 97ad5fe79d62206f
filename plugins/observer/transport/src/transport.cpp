// Circulation and transport observers: cycle_time, cycle_dispersion, einstein_dispersion,
// cg_angular_velocity and diffusion_model, one per header. The analysis itself lives in
// transport.hpp and gmix/fit/diffusion.hpp; these classes only gather samples.
#include "cg_angular_velocity.hpp"
#include "cycle_dispersion.hpp"
#include "cycle_time.hpp"
#include "diffusion_model.hpp"
#include "einstein_dispersion.hpp"

#include <gmix/plugin/plugin.hpp>

using namespace gmix::transport;

GMIX_PLUGIN(
    "transport", "0.1.0",
    GMIX_OBSERVER(CycleTime, "cycle_time",
                  "cycle time of particles around the shaft by quadrant crossings: every cycle, "
                  "mean, median, histogram"),
    GMIX_OBSERVER(CycleDispersionObs, "cycle_dispersion",
                  "axial dispersion per circulation cycle (m^2/cycle and m^2/s)"),
    GMIX_OBSERVER(EinsteinDispersion, "einstein_dispersion",
                  "axial dispersion D(dt) from the mean-removed MSD, sweep, exponent and "
                  "confinement check"),
    GMIX_OBSERVER(CgAngularVelocity, "cg_angular_velocity",
                  "coarse-grained xy fields (rho, phi, v, v_theta, omega) and the mass-weighted "
                  "mean angular velocity"),
    GMIX_OBSERVER(DiffusionModelObs, "diffusion_model",
                  "1-D diffusion model of the axial Lacey curve: predictions from measured D and "
                  "the fit of D"))
