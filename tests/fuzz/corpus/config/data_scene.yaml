name: data_scene
time: {dt: 1.0e-5, end: 0.001}
species: [{name: pp, density: 650}]
particles:
  - {species: pp, placement: file, file: neg_diameter.data}
contact:
  - {model: hertz, E: 1.0e7, nu: 0.3, restitution: 0.5}
geometry:
  - {model: plane, point: [0, 0, 0], normal: [0, 0, 1]}
