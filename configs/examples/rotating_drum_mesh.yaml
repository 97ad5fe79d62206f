# The rotating drum of rotating_drum.yaml built from an STL mesh (drum.stl, written by
# apps/tools/make_drum_stl.py: 96 side facets and two end walls, 384 triangles; make_drum_stl.py drum.stl --length 0.024), turning with the
# same schedule through the mesh plugin's motion:. Compare the two with apps/tools/drum_check.py.
#
# A rotating drum, the classic mixing benchmark: a horizontal cylinder (R = 40 mm, 24 mm long,
# end walls) turning about its axis with its end walls, 35 % filled with 3.6-4.4 mm spheres.
# The bed is poured and settles at rest for 0.8 s, then the drum spins up to 5 rpm over 0.5 s
# (Froude number omega^2 R / g = 1.1e-3: the rolling regime). The bulk of the bed turns with
# the drum as a solid body; a thin layer flows down the free surface at the dynamic angle of
# repose. apps/tools/drum_check.py measures both from the trajectory (docs/geometry.md).
name: rotating_drum_mesh
seed: 1
time:
  dt: {rayleigh_fraction: 0.2}
  end: 8.0
  v_check: 0.5
species:
  - {name: pp, density: 650}
particles:
  - species: pp
    mass: 0.0164                # kg = fill 0.35 x V 1.206e-4 m^3 x 390 kg/m^3 (bulk)
    radius: {classes: {diameter: [0.0036, 0.004, 0.0044], volume_fraction: [0.3, 0.4, 0.3]}}
    region: {min: [-0.04, -0.04, 0.0], max: [0.04, 0.04, 0.024], cylinder_radius: 0.04}
    insert: {start: 0, interval: 0.01, duration: 0.3, fill_floor: true, fill_solid_fraction: 0.57,
             fill_radius: 0.04, fill_length: 0.024, wall_margin: 0.001, max_drop_height: 0.02}
contact:
  - {model: hertz, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5}
  - {model: mindlin, mu_s: 0.5}
  - {model: rolling, mu_r: 0.05}
geometry:
  - {model: mesh, name: drum, file: drum.stl,
     motion: {axis: [0, 0, 1], point: [0, 0, 0], rpm_schedule: {t: [0.8, 1.3], rpm: [0, 5]}}}
observers:
  - {model: h5md_writer, interval: 0.1, fields: [position, velocity, radius, species, id]}
  - {model: progress, interval: 1.0}
checkpoint: {wall_minutes: 5, at_end: false}
checks:
  phases: [{name: filling, until: 0.3}, {name: settling, until: 0.8}, {name: turning}]
