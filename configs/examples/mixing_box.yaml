# Two labelled halves of a granular gas mix in a closed box (no gravity, elastic,
# frictionless): the Lacey index along x rises from the segregated value towards 1, and the
# lacey observer fits the mixing time with one-sigma errors.
name: mixing_box
seed: 11
time: {dt: 1.0e-5, end: 0.8}
gravity: [0, 0, 0]
species:
  - {name: red, density: 2500}
  - {name: blue, density: 2500}
particles:
  - {species: red, count: 500, radius: {uniform: [1.0e-3, 1.4e-3]}, velocity_spread: 1.0,
     region: {min: [0, 0, 0], max: [0.02, 0.03, 0.03]}}
  - {species: blue, count: 500, radius: {uniform: [1.0e-3, 1.4e-3]}, velocity_spread: 1.0,
     region: {min: [0.02, 0, 0], max: [0.04, 0.03, 0.03]}}
contact: {model: linear_spring_dashpot, tc_ref: 2.0e-4, restitution: 1.0, mu_s: 0}
geometry:
  - {model: box, name: walls, min: [0, 0, 0], max: [0.04, 0.03, 0.03]}
observers:
  - {model: lacey, name: lacey_axial, mode: axial, axis: x, red_species: red, interval: 0.01}
  - {model: lacey, name: lacey_cross, mode: cross_section, axis: z, bins: 5, red_species: red, interval: 0.01}
  - {model: energy, interval: 0.05}
  - {model: progress}
