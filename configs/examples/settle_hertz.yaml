# The paper's contact model (Hertz + Mindlin + rolling, the HSBR defaults: E = 1.325 GPa,
# G = 0.4 GPa, nu = 0.25, stiffness reduced 1e3, e = 0.5, mu_s = 0.8, mu_r = 0.4) on 2,000
# polypropylene-like spheres settling in a box, with dt = 0.2 x the Rayleigh time.
name: settle_hertz
seed: 3
time:
  dt: {rayleigh_fraction: 0.2}
  end: 0.6            # s
  v_check: 1.0        # m/s, reference impact speed for the collision check
species:
  - {name: pp, density: 669}        # kg/m^3 (scaled powder, hsbr.md)
particles:
  - species: pp
    count: 2000
    radius: {uniform: [1.0e-3, 1.5e-3]}   # m
    region: {min: [0.0, 0.02, 0.0], max: [0.04, 0.12, 0.04]}
contact:
  - {model: hertz, restitution: 0.5, stiffness_scale: 1.0e-3}
  - {model: mindlin, mu_s: 0.8}
  - {model: rolling, mu_r: 0.4}
geometry:
  - {model: box, name: container, min: [0, 0, 0], max: [0.04, 0.13, 0.04], open: [y+]}
observers:
  - {model: energy, every: 500}
  - {model: progress}
