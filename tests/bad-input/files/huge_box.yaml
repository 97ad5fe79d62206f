# 50 particles in a 2e6 m box: the cell grid must stay bounded by the particles (it once overflowed)
time: {dt: 1.0e-5, end: 0.001}
species: [{name: pp, density: 650}]
particles:
  - {species: pp, count: 50, radius: 0.002, region: {min: [-1.0e6, -1.0e6, -1.0e6], max: [1.0e6, 1.0e6, 1.0e6]}}
contact:
  - {model: hertz}
geometry:
  - {model: box, min: [-1.0e6, -1.0e6, -1.0e6], max: [1.0e6, 1.0e6, 1.0e6]}
