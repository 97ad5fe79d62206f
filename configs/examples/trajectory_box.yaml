# A settling box that writes its trajectory (H5MD + XDMF for ParaView): 300 spheres of two sizes,
# frames every 2 ms. Run: build/bin/gmix run configs/examples/trajectory_box.yaml --out out/traj
# then open out/traj/trajectory.xdmf in ParaView ("XDMF Reader", not Xdmf3; Glyph filter, scale by radius).
name: trajectory_box
time: {dt: 1.0e-5, end: 0.02}
species: [{name: glass, density: 2500}]
particles:
  - {species: glass, count: 200, radius: 1.0e-3, region: {min: [0, 0, 0], max: [0.02, 0.02, 0.03]}}
  - {species: glass, count: 100, radius: 1.5e-3, region: {min: [0, 0, 0], max: [0.02, 0.02, 0.03]}}
contact: {model: linear_spring_dashpot, kn: 2000, restitution: 0.5, mu_s: 0.3}
geometry: [{model: box, min: [0, 0, 0], max: [0.02, 0.02, 0.03]}]
observers:
  - {model: h5md_writer, interval: 0.002, fields: [position, velocity, angular_velocity, radius, species, id]}
  - {model: h5md_writer, name: large, file: large.h5, subset: large, d_large: 2.5e-3, interval: 0.001, fields: [position, id], compression: 0}
