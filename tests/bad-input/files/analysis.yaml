# An offline analysis of the tiny stirred bed's trajectory (gmix analyze TRAJECTORY --config this).
name: analysis
species:
  - {name: pp, density: 650}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.03, z_min: 0.0, z_max: 0.04}
observers:
  - {model: lacey, name: lacey_axial, mode: axial, label_source: axial_split, t_label: 0.4, bins: 4, split_range: [0, 0.04]}
  - {model: cycle_time, name: cycle_time, t_label: 0.4, d_large: 0.004}
