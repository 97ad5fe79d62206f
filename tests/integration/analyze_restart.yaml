# Offline analysis of the trajectory of tests/integration/restart.yaml (ctest analyze_offline):
# the same Lacey observers as in the run, on the saved frames. Species and the time step come
# from the trajectory; the agitator is given so that observers see its rotation.
name: analyze_restart
geometry:
  - {model: hsbr_agitator, name: agitator, rpm: 60, shaft_diameter: 0.02, vessel_radius: 0.067, tip_clearance: 0.007,
     blade_thickness: 0.003, blade_pair_spacing_deg: 90, blade_position_offset_deg: 180}
observers:
  - {model: lacey, name: lacey_axial, mode: axial, label_source: axial_split, t_label: 0.15, interval: 0.01, fit: false}
  - {model: lacey, name: lacey_radial, mode: cross_section, label_source: radial_split, t_label: 0.15, interval: 0.01, fit: false}
  - {model: cg_angular_velocity, name: cg, t_label: 0.15, interval: 0.01, window: [0, 1], radius: 0.067, length: 0.15, r_exclude: 0.01}
