# The bad-input catalogue, read by run.sh: bad NAME EXIT 'FRAGMENT' ARGS...
# {base}: configs/examples/study_tiny_scene.yaml, {files}: tests/bad-input/files, {tmp}: scratch.

# ---- the command line -------------------------------------------------------------------------
bad no_command 2 'no command given'
bad unknown_command 2 "did you mean 'run'" rnu
bad run_without_config 2 'usage: gmix run CONFIG' run
bad check_without_config 2 'usage: gmix check CONFIG' check
bad missing_config 2 'no such file or not readable' run {tmp}/none.yaml
bad unknown_option 2 "unknown option '--frobnicate'" run {base} --frobnicate
bad option_without_value 2 'option --out needs a value' run {base} --out
bad extra_argument 2 "unexpected argument 'second.yaml'" check {base} second.yaml
bad threads_zero 2 '--threads expects a positive integer' check {base} --threads 0
bad threads_text 2 '--threads expects a positive integer' check {base} --threads abc
bad threads_trailing 2 '--threads expects a positive integer' check {base} --threads 2abc
bad threads_too_many 2 'more than 4 x the' check {base} --threads 100000
bad threads_negative 2 '--threads expects a positive integer' check {base} --threads -3
bad stop_at_zero 2 '--stop-at expects a step number' run {base} --out {tmp}/o --stop-at 0
bad stop_at_trailing 2 '--stop-at expects a step number' run {base} --out {tmp}/o --stop-at 5abc
bad restart_force_alone 2 '--restart-force needs --restart' run {base} --out {tmp}/o --restart-force
bad write_config_in_run 2 '--write-config belongs to gmix check' run {base} --write-config {tmp}/c.yaml
bad until_in_run 2 '--until belongs to gmix analyze' run {base} --until 1
bad until_text 2 '--until expects a time in s' analyze {tmp}/t.h5 --config {base} --until soon
bad describe_unknown 2 "no component named 'hertzz' (did you mean 'hertz'?)" describe hertzz
bad describe_without_name 2 'usage: gmix describe NAME' describe
bad bench_unknown 2 "unknown benchmark 'speed'" bench speed
bad plot_missing_results 2 'does not exist' plot {tmp}/none.h5
# a PATH whose only python3 lacks numpy/h5py/yaml (and no GMIX_PYTHON): one clear line
mkdir -p "$work/nopy"
printf '#!/bin/sh\nexit 1\n' > "$work/nopy/python3" && chmod +x "$work/nopy/python3"
printf '#!/bin/sh\nexec /usr/bin/env -u GMIX_PYTHON PATH=%s %s "$@"\n' "$work/nopy" "$gmix" \
  > "$work/gmix-nopy" && chmod +x "$work/gmix-nopy"
real_gmix=$gmix gmix=$work/gmix-nopy
bad plot_no_python 2 'no python3 on PATH imports numpy, h5py and yaml' plot {tmp}/none.h5
bad study_no_python 2 'or set GMIX_PYTHON to a python3 that has them' study {tmp}/none.yaml
gmix=$real_gmix
# the accuracy map gmix check quotes: missing or malformed, named in one line
GMIX_ACCURACY_MAP="$files/none_map.yaml" bad accuracy_map_missing 2 'GMIX_ACCURACY_MAP=' check {base}
GMIX_ACCURACY_MAP="$files/bad_map.yaml" bad accuracy_map_malformed 2 "entries[0] needs 'block' as text" check {base}
# started as several MPI processes: refused before anything is read or written
OMPI_COMM_WORLD_SIZE=2 bad several_mpi_processes 2 'built without MPI' run {base} --out {tmp}/mpi2
PMI_SIZE=3 bad several_pmi_processes 2 '3 copies would write the same output folder' run {base} --out {tmp}/mpi3
bad set_takes_one_value 2 "unexpected argument 'extra' for gmix check" check {base} --set time.end=1 extra
bad option_of_other_command 2 '--markdown belongs to gmix describe, not gmix run' run {base} --markdown
bad option_misspelt 2 "did you mean '--threads'" run {base} --thread 2
bad out_empty 2 "--out needs a path, got ''" run {base} --out ''
bad restart_empty 2 "--restart needs a path, got ''" run {base} --out {tmp}/o --restart ''
bad write_config_empty 2 "--write-config needs a path" check {base} --write-config ''
bad out_is_file 2 'this is a file, not a folder' run {base} --out {files}/empty.yaml
bad write_config_directory 2 'this is a folder; give a file name' check {base} --write-config {tmp}
bad write_config_no_folder 2 'cannot write' check {base} --write-config /proc/nothere/c.yaml
bad stop_at_huge 2 '--stop-at expects a step number' run {base} --out {tmp}/o --stop-at 99999999999999999999
bad threads_empty 2 '--threads expects a positive integer' check {base} --threads ''
bad until_negative 2 '--until expects a time in s' analyze {tmp}/t.h5 --config {base} --until -1
bad until_nan 2 '--until expects a time in s' analyze {tmp}/t.h5 --config {base} --until nan
bad analyze_without_config 2 'usage: gmix analyze TRAJECTORY --config ANALYSIS.yaml' analyze {tmp}/t.h5
bad describe_extra_argument 2 "unexpected argument 'extra' for gmix describe" describe hertz extra
bad plugins_extra_argument 2 "unexpected argument 'extra' for gmix plugins" plugins extra
bad version_extra_argument 2 "unexpected argument 'extra' for gmix version" version extra
bad bench_without_benchmark 2 'usage: gmix bench accuracy|scenes' bench
bad bench_threads_text 2 '--threads expects an integer from 1 to' bench scenes --threads abc --quick
bad bench_repeat_text 2 '--repeat expects an integer from 1 to 1000' bench scenes --repeat x --quick
bad bench_scenes_unknown_option 2 "unknown option '--frob'" bench scenes --frob
bad bench_accuracy_unknown_option 2 "unknown argument '--frob'" bench accuracy --frob
bad bench_variant_malformed 2 '--variant expects NAME:key=value' bench scenes --variant nocolon --quick
bad bench_scene_unknown 2 "unknown scene 'foo'" bench scenes --scene foo --quick

# ---- --set ------------------------------------------------------------------------------------
bad set_without_equals 2 "--set 'time.end': expected key.path=value" check {base} --set time.end
bad set_without_key 2 "expected key.path=value" check {base} --set =3
bad set_bad_yaml 2 "the value is not valid YAML" check {base} --set 'time.end=[1'
bad set_index_beyond 2 "'geometry' has 2 entries (0 to 1), there is no entry 7" check {base} --set geometry.7.rpm=1
bad set_unknown_name 2 "or a name (vessel, agitator)" check {base} --set geometry.shaft.rpm=1
bad set_shared_model 2 "entries named or of model 'lacey'" check {base} --set observers.lacey.bins=3
bad set_inside_value 2 "'seed' is a value, not a block" check {base} --set seed.x=1
bad set_inside_name 2 "is a value, not a block" check {base} --set species.0.name.x=1
bad set_empty_component 2 'empty component' check {base} --set time..end=1
bad set_unknown_key 2 "unknown key 'frobnicate'" check {base} --set time.frobnicate=1
bad set_list_by_key 2 "'species' is a list; give an index (0 to 0) or a name (pp)" check {base} --set species.name=x

# ---- the config file --------------------------------------------------------------------------
bad yaml_unterminated_quote 2 'unterminated_quote.yaml' check {files}/unterminated_quote.yaml
bad yaml_duplicate_key 2 "duplicate key 'dt'" check {files}/duplicate_key.yaml
bad yaml_two_documents 2 'second YAML document' check {files}/two_documents.yaml
bad yaml_list_key 2 'list_key.yaml:4:3: a key is a list' check {files}/list_key.yaml
bad yaml_map_key 2 'map_key.yaml:3:3: a key is a map' check {files}/map_key.yaml
bad set_list_key 2 "--set 'time={[end]: 1}':1:2: a key is a list" check {base} --set 'time={[end]: 1}'
bad yaml_nul_byte 2 'NUL' check {files}/nul_byte.yaml
bad yaml_invalid_utf8 2 'UTF-8' check {files}/invalid_utf8.yaml
bad yaml_empty 2 "missing required block 'time:'" check {files}/empty.yaml
bad yaml_runaway_comma 2 'runaway_comma.yaml:2:1: the YAML parser makes no progress' check {files}/runaway_comma.yaml
bad yaml_runaway_quoted 2 'runaway_quoted.yaml:1:4: the YAML parser makes no progress' check {files}/runaway_quoted.yaml
bad yaml_runaway_found_by_fuzzing 2 'runaway_comma_found.yaml:1:1: the YAML parser makes no progress' check {src}/tests/fuzz/corpus/config/runaway_comma_found.yaml
bad set_runaway_comma 2 "--set 'time.end=, 3': the value is not valid YAML" check {base} --set 'time.end=, 3'
bad yaml_top_list 2 'must be a map of top-level keys' check {files}/top_list.yaml
bad config_is_directory 2 'is a directory' check {files}
bad config_is_device 2 'not a regular file' check /dev/zero

# ---- time, species, particles -----------------------------------------------------------------
bad dt_negative 2 "'dt' in time" check {base} --set time.dt=-1
bad dt_zero 2 "'dt' in time" check {base} --set time.dt=0
bad dt_nan 2 "'dt' in time" check {base} --set time.dt=.nan
bad dt_text 2 "'dt' in time" check {base} --set time.dt=fast
bad rayleigh_fraction_one 2 "rayleigh_fraction" check {base} --set time.dt.rayleigh_fraction=1.5
bad end_negative 2 "'end' in time" check {base} --set time.end=-1
bad end_infinite 2 "'end' in time" check {base} --set time.end=.inf
bad seed_negative 2 "'seed'" check {base} --set seed=-1
bad seed_text 2 "'seed'" check {base} --set seed=abc
bad density_negative 2 "'density'" check {base} --set species.0.density=-5
bad density_zero 2 "'density'" check {base} --set species.0.density=0
bad species_empty_name 2 "a species needs a non-empty name" check {base} --set "species.0.name=''"
bad species_unknown 2 "species 'glass'" check {base} --set particles.0.species=glass
bad mass_negative 2 "'mass'" check {base} --set particles.0.mass=-1
bad mass_zero 2 "'mass'" check {base} --set particles.0.mass=0
bad volume_fractions_sum 2 'the volume fractions add up to 3' check {base} --set 'particles.0.radius.classes.volume_fraction=[1, 1, 1]'
bad diameter_negative 2 'diameter' check {base} --set 'particles.0.radius.classes.diameter=[-0.004, 0.004, 0.0044]'
bad region_inverted 2 "region" check {base} --set 'particles.0.region.min=[0.03, 0.03, 0.04]'
bad insert_interval_zero 2 "'interval'" check {base} --set particles.0.insert.interval=0
bad top_unknown_key 2 "unknown key 'tmie' in the top level" check {base} --set tmie=1
bad name_empty 2 'the run name must not be empty' check {base} --set "name=''"
bad seed_fraction 2 "expected an integer, got '1.5'" check {base} --set seed=1.5
bad seed_huge 2 "expected an integer, got '1e30'" check {base} --set seed=1e30
bad dt_null 2 "missing required key 'dt'" check {base} --set time.dt=~
bad end_zero 2 "'end' in time from --set 'time.end=0': must be > 0" check {base} --set time.end=0
bad end_empty 2 'missing time.end' check {base} --set time.end=
bad v_check_negative 2 "'v_check' in time" check {base} --set time.v_check=-1
bad rayleigh_fraction_zero 2 "'rayleigh_fraction' in time.dt" check {base} --set time.dt.rayleigh_fraction=0
bad time_not_a_map 2 "got a single value in time from --set 'time=3'" check {base} --set time=3
bad time_unknown_key_in_set 2 "unknown key 'frob' in time from --set" check {base} --set 'time={dt: 1e-5, end: 1, frob: 2}'
bad density_nan 2 "'density' in species[0]" check {base} --set species.0.density=.nan
bad species_twice 2 "species 'pp' defined twice" check {base} --set 'species=[{name: pp, density: 650}, {name: pp, density: 700}]'
bad species_without_density 2 "missing required key 'density'" check {base} --set 'species=[{name: pp}]'
bad species_empty_list 2 "missing 'species:'" check {base} --set 'species=[]'
bad particles_empty_list 2 "missing 'particles:'" check {base} --set 'particles=[]'
bad particles_not_list 2 "'particles' in the top level from --set 'particles=3': expected a list" check {base} --set particles=3
bad radius_negative 2 "'radius' in particles[0]" check {base} --set particles.0.radius=-0.002
bad radius_nanometre 2 'gmix models particles of at least 1e-7 m' check {base} --set particles.0.radius=1e-9 --set particles.0.mass=~ --set particles.0.count=10
bad radius_nanometre_mass 2 'more than the 1e+09 a run can hold' check {base} --set particles.0.radius=1e-9
bad classes_lengths_differ 2 'diameter and volume_fraction need the same length' check {base} --set 'particles.0.radius.classes.volume_fraction=[0.5, 0.5]'
bad region_degenerate 2 'region.max must exceed region.min' check {base} --set 'particles.0.region.max=[-0.03, -0.03, 0.0]'
bad count_trillion 2 'more than the 1e+09 a run can hold' check {base} --set particles.0.mass=~ --set particles.0.count=1000000000000
bad count_beyond_memory 2 'or set checks.memory: warn' check {base} --set particles.0.mass=~ --set particles.0.count=100000000
bad mass_megatonne 2 'mass 1e+06 kg gives about' check {base} --set particles.0.mass=1e6
bad count_zero 2 "'count' in particles[0]" check {base} --set particles.0.mass=~ --set particles.0.count=0
bad insert_duration_negative 2 "'duration' in particles[0].insert" check {base} --set particles.0.insert.duration=-1
bad max_drop_negative 2 "'max_drop_height'" check {base} --set particles.0.insert.max_drop_height=-1
bad fill_fraction_above_one 2 "'fill_solid_fraction'" check {base} --set particles.0.insert.fill_solid_fraction=1.5
bad insert_key_misspelt 2 "did you mean 'duration'?" check {base} --set particles.0.insert.duraton=1
bad vector_two_numbers 2 'expected a list of three numbers' check {base} --set 'particles.0.region.min=[0, 0]'
bad vector_text 2 "expected a number, got 'a'" check {base} --set 'particles.0.region.min=[a, b, c]'
bad explicit_outside 2 'position 1 at (0.05, 0, 0.02) m lies behind a wall (shell)' check {base} --set 'particles=[{species: pp, placement: explicit, radius: 0.002, positions: [[0, 0, 0.02], [0.05, 0, 0.02]]}]'

# ---- contact laws -----------------------------------------------------------------------------
bad contact_unknown_model 2 "did you mean 'hertz'" check {base} --set contact.0.model=hertzz
bad young_negative 2 "'E'" check {base} --set contact.0.E=-1
bad poisson_too_large 2 "'nu'" check {base} --set contact.0.nu=0.7
bad restitution_above_one 2 "'restitution'" check {base} --set contact.0.restitution=1.5
bad restitution_zero 2 "'restitution'" check {base} --set contact.0.restitution=0
bad stiffness_scale_zero 2 "'stiffness_scale'" check {base} --set contact.0.stiffness_scale=0
bad friction_negative 2 "'mu_s'" check {base} --set contact.1.mu_s=-0.1
bad rolling_negative 2 "'mu_r'" check {base} --set contact.2.mu_r=-0.1
bad coulomb_test_unknown 2 "coulomb_test" check {base} --set contact.1.coulomb_test=maybe
bad young_nan 2 "'E' in contact[0] (hertz)" check {base} --set contact.0.E=.nan
bad shear_modulus_negative 2 "'G' in contact[0]" check {base} --set contact.0.G=-1
bad poisson_too_low 2 "'nu' in contact[0]" check {base} --set contact.0.nu=-1
bad moduli_mode_unknown 2 "'magic' is not one of" check {base} --set contact.0.moduli_mode=magic
bad clamp_not_bool 2 'expected true or false' check {base} --set contact.0.clamp_tensile_normal=maybe
bad materials_without_species 2 "missing required key 'species'" check {base} --set 'contact.0.materials=[{frob: 1}]'
bad pairs_unknown_species 2 'unknown species in pairs' check {base} --set 'contact.0.pairs=[{species: [pp, glass]}]'
bad tangential_factor_zero 2 "'tangential_stiffness_factor'" check {base} --set contact.1.tangential_stiffness_factor=0
bad history_rotation_unknown 2 "'history_rotation'" check {base} --set contact.1.history_rotation=spin
bad tangential_damping_number 2 "'tangential_damping'" check {base} --set contact.1.tangential_damping=2
bad rolling_damping_negative 2 "'rolling_damping_factor'" check {base} --set contact.2.rolling_damping_factor=-1
bad rolling_lever_unknown 2 "'rolling_lever'" check {base} --set contact.2.rolling_lever=R
bad contact_empty_list 2 'the list composes no contact law' check {base} --set 'contact=[]'
bad contact_scalar 2 "got a single value in contact from --set 'contact=hertz'" check {base} --set contact=hertz
bad contact_without_model 2 "missing required key 'model' (contact plugin name)" check {base} --set 'contact.1={mu_s: 0.5}'
bad contact_two_normal_laws 2 'already filled by another model' check {base} --set 'contact.1={model: hertz}'
bad contact_no_normal_law 2 "no contact model fills the 'normal' slot" check {base} --set 'contact=[{model: mindlin}]'
bad contact_key_unknown 2 "unknown key 'youngs' in contact[0] (hertz)" check {base} --set contact.0.youngs=1
bad linear_stiffness_negative 2 "'kn' in contact[0] (linear_spring_dashpot)" check {base} --set 'contact=[{model: linear_spring_dashpot, kn: -1}]'

# ---- geometry ---------------------------------------------------------------------------------
bad geometry_unknown_model 2 "did you mean" check {base} --set geometry.vessel.model=cylinder_shel
bad vessel_radius_negative 2 "'radius'" check {base} --set geometry.vessel.radius=-0.03
bad duplicate_geometry_names 2 "two geometries named 'agitator'" check {base} --set geometry.vessel.name=agitator
bad rotation_sign_zero 2 'rotation_sign' check {base} --set geometry.agitator.rotation_sign=0
bad blade_widths_empty 2 'blade_widths' check {base} --set 'geometry.agitator.blade_widths=[]'
bad no_room_for_blades 2 'tip_clearance' check {base} --set geometry.agitator.tip_clearance=0.05
bad edge_radius_too_large 2 'edge radius' check {base} --set geometry.agitator.blade_edge_radius=0.01
bad blades_too_wide 2 'do not fit the length' check {base} --set 'geometry.agitator.blade_widths=[0.03, 0.03]'
bad rpm_nan 2 "'rpm'" check {base} --set geometry.agitator.rpm=.nan
bad pitch_nonzero 2 'blade_pitch_deg' check {base} --set geometry.agitator.blade_pitch_deg=10
bad gap_check_unknown 2 'gap_check' check {base} --set geometry.agitator.gap_check=sometimes
bad gap_check_error 2 'pinch band' check {base} --set geometry.agitator.gap_check=error --set geometry.agitator.tip_clearance=0.005
bad vessel_radius_zero 2 "'radius' in geometry[0] (cylinder_shell)" check {base} --set geometry.vessel.radius=0
bad vessel_z_inverted 2 'z_max must exceed z_min' check {base} --set geometry.vessel.z_max=-0.01
bad end_plates_not_bool 2 "'end_plates'" check {base} --set geometry.vessel.end_plates=maybe
bad rpm_negative 2 "'rpm' in geometry[1] (hsbr_agitator)" check {base} --set geometry.agitator.rpm=-5
bad rpm_absurd 2 'resolves the shortest collision' check {base} --set geometry.agitator.rpm=1e9
bad rotation_sign_two 2 "'rotation_sign'" check {base} --set geometry.agitator.rotation_sign=2
bad start_time_negative 2 "'start_time'" check {base} --set geometry.agitator.start_time=-1
bad spin_up_negative 2 "'spin_up'" check {base} --set geometry.agitator.spin_up=-1
bad shaft_length_zero 2 "'length' in geometry[1]" check {base} --set geometry.agitator.length=0
bad shaft_too_thick 2 'leaves no blade between shaft and tip' check {base} --set geometry.agitator.shaft_diameter=0.07
bad blades_beyond_shell 2 "geometry 'agitator' reaches 0.01103 m into geometry 'vessel' (shell)" check {base} --set geometry.agitator.vessel_radius=0.05
bad shaft_longer_than_vessel 2 "geometry 'vessel' reaches 0.005 m into geometry 'agitator' (shaft)" check {base} --set geometry.agitator.length=0.1
bad blade_thickness_zero 2 "'blade_thickness'" check {base} --set geometry.agitator.blade_thickness=0
bad blade_thickness_huge 2 'does not fit a blade of thickness 0.05 m' check {base} --set geometry.agitator.blade_thickness=0.05
bad shaft_edge_too_large 2 "'shaft_edge_radius'" check {base} --set geometry.agitator.shaft_edge_radius=0.02
bad blade_width_negative 2 "every entry must be > 0, got -0.018" check {base} --set 'geometry.agitator.blade_widths=[-0.018, 0.018]'
bad blades_per_position_zero 2 "'blades_per_position'" check {base} --set geometry.agitator.blades_per_position=0
bad end_gap_negative 2 "'end_gap'" check {base} --set geometry.agitator.end_gap=-0.001
bad end_gap_too_wide 2 'do not fit the length 0.04 m' check {base} --set geometry.agitator.end_gap=0.05
bad blade_gap_negative 2 "'blade_gap_axial'" check {base} --set geometry.agitator.blade_gap_axial=-1
bad blade_r_in_above_r_out 2 'r_in = 0.02 m is not below r_out = 0.01 m' check {base} --set 'geometry.agitator.blades=[{z: [0.01, 0.02], angle_deg: 0, r_in: 0.02, r_out: 0.01}]'
bad blade_tip_beyond_vessel 2 'reaches beyond the vessel radius' check {base} --set 'geometry.agitator.blades=[{z: [0.01, 0.02], angle_deg: 0, r_in: 0.005, r_out: 0.04}]'
bad blades_overlapping 2 'blades[0] and blades[1] overlap' check {base} --set 'geometry.agitator.blades=[{z: [0.01, 0.02], angle_deg: 0, r_in: 0.005, r_out: 0.02}, {z: [0.015, 0.025], angle_deg: 0, r_in: 0.005, r_out: 0.02}]'
bad blade_z_inverted 2 'expected [z_start, z_end] with z_end > z_start' check {base} --set 'geometry.agitator.blades=[{z: [0.02, 0.01], angle_deg: 0}]'
bad blade_beyond_shaft 2 'leaves the shaft length' check {base} --set 'geometry.agitator.blades=[{z: [0.03, 0.05], angle_deg: 0, r_in: 0.005, r_out: 0.02}]'
bad blade_without_angle 2 "missing required key 'angle_deg'" check {base} --set 'geometry.agitator.blades=[{z: [0.01, 0.02]}]'
bad geometry_scalar 2 "'geometry' in the top level from --set 'geometry=3': expected a list" check {base} --set geometry=3
bad geometry_without_model 2 "missing required key 'model' (geometry plugin name)" check {base} --set 'geometry.vessel={radius: 0.03}'
bad geometry_none_for_power 2 'no rotating geometry' check {base} --set 'geometry=[]'
bad box_inverted 2 'box max must exceed min' check {base} --set 'geometry=[{model: box, min: [0, 0, 0], max: [-1, 1, 1]}]'
bad plane_normal_zero 2 'must not be the zero vector' check {base} --set 'geometry=[{model: plane, point: [0, 0, 0], normal: [0, 0, 0]}]'
bad plane_normal_nan 2 "'normal' in geometry[0] (plane)" check {base} --set 'geometry=[{model: plane, point: [0, 0, 0], normal: [0, .nan, 1]}]'

# ---- observers --------------------------------------------------------------------------------
bad observer_unknown_model 2 "did you mean 'lacey'" check {base} --set observers.lacey_axial.model=laceyy
bad lacey_bins_huge 2 "'bins'" check {base} --set observers.lacey_radial.bins=65536
bad lacey_bins_zero 2 "'bins'" check {base} --set observers.lacey_axial.bins=0
bad lacey_split_nan 2 "'split'" check {base} --set observers.lacey_axial.split=.nan
bad lacey_mode_unknown 2 "'mode'" check {base} --set observers.lacey_axial.mode=diagonal
bad interval_negative 2 "'interval'" check {base} --set observers.lacey_axial.interval=-1
bad diffusion_model_missing_lacey 2 "nothere" check {base} --set observers.diffusion_model.lacey=nothere
bad diffusion_model_missing_dispersion 2 "nothere" check {base} --set 'observers.diffusion_model.dispersion=[nothere]'
bad power_draw_missing_geometry 2 "nothere" check {base} --set observers.power_draw.geometry=nothere
bad h5md_empty_file 2 "'file'" check {base} --set "observers.h5md_writer.file=''"
bad h5md_unknown_field 2 "fields" check {base} --set 'observers.h5md_writer.fields=[position, colour]'
bad checks_abort_negative 2 "abort_overlap" check {base} --set checks.abort_overlap=-1
bad checkpoint_every_negative 2 "'every'" check {base} --set checkpoint.every=-5
bad lacey_every_and_interval 2 "give either 'every' (steps) or 'interval' (s), not both" check {base} --set observers.lacey_axial.every=10
bad lacey_axis_unknown 2 "'w' is not one of x | y | z" check {base} --set observers.lacey_axial.axis=w
bad lacey_label_source_unknown 2 "'label_source'" check {base} --set observers.lacey_axial.label_source=colour
bad lacey_split_range_reversed 2 "'split_range'" check {base} --set 'observers.lacey_axial.split_range=[0.04, 0]'
bad lacey_split_range_short 2 "'split_range'" check {base} --set 'observers.lacey_axial.split_range=[0.04]'
bad lacey_split_outside 2 'lies outside split_range' check {base} --set observers.lacey_axial.split=5
bad lacey_split_word 2 "expected midplane | mass_median | a number, got 'left'" check {base} --set observers.lacey_axial.split=left
bad lacey_red_species_unknown 2 "unknown red_species 'glass'" check {base} --set observers.lacey_axial.label_source=species --set observers.lacey_axial.red_species=glass
bad lacey_column_unknown 2 "no per-particle column 'nothere'" check {base} --set observers.lacey_axial.label_source=column --set observers.lacey_axial.label_column=nothere
bad lacey_denominator_unknown 2 "'denominator'" check {base} --set observers.lacey_axial.denominator=N
bad lacey_random_variance_unknown 2 "'random_variance'" check {base} --set observers.lacey_axial.random_variance=exact
bad lacey_bin_mode_unknown 2 "'bin_mode'" check {base} --set observers.lacey_axial.bin_mode=static
bad lacey_fit_threshold_zero 2 "'fit_threshold'" check {base} --set observers.lacey_axial.fit_threshold=0
bad lacey_fit_end_negative 2 "'fit_end_factor'" check {base} --set observers.lacey_axial.fit_end_factor=-1
bad lacey_t_label_negative 2 "'t_label' in observers[0] (lacey)" check {base} --set observers.lacey_axial.t_label=-1
bad cycle_direction_unknown 2 "'direction' in observers[2] (cycle_time)" check {base} --set observers.cycle_time.direction=up
bad cycle_d_large_zero 2 "'d_large' in observers[2]" check {base} --set observers.cycle_time.d_large=0
bad cycle_d_large_above_all 2 'no particle of the run is larger' check {base} --set observers.cycle_time.d_large=1
bad cycle_histogram_zero 2 "'histogram_bins'" check {base} --set observers.cycle_time.histogram_bins=0
bad cycle_r_min_negative 2 "'r_min'" check {base} --set observers.cycle_time.r_min=-1
bad cycle_size_class_unknown 2 "'size_class'" check {base} --set observers.cycle_time.size_class=small
bad cycle_start_negative 2 "'cycle_start'" check {base} --set observers.cycle_time.cycle_start=-1
bad dispersion_direction_unknown 2 "'direction' in observers[3] (cycle_dispersion)" check {base} --set observers.cycle_dispersion.direction=up
bad dispersion_d_large_above_all 2 'no particle of the run is larger' check {base} --set observers.cycle_dispersion.d_large=0.5
bad einstein_dt_zero 2 "'einstein_dt'" check {base} --set observers.einstein.einstein_dt=0
bad einstein_stride_unknown 2 "'window_stride'" check {base} --set observers.einstein.window_stride=random
bad einstein_sweep_negative 2 "'sweep_per_decade'" check {base} --set observers.einstein.sweep_per_decade=-1
bad einstein_alpha_reversed 2 'expected [low, high] in s with low < high' check {base} --set 'observers.einstein.alpha_range=[0.5, 0.05]'
bad einstein_alpha_single 2 "'alpha_range'" check {base} --set 'observers.einstein.alpha_range=[0.5]'
bad einstein_length_zero 2 "'length' in observers[4]" check {base} --set observers.einstein.length=0
bad einstein_t_skip_negative 2 "'t_skip'" check {base} --set observers.einstein.t_skip=-1
bad einstein_confined_range_single 2 "'confined_range'" check {base} --set 'observers.einstein.confined_range=[1]'
bad einstein_d_large_above_all 2 'no particle of the run is larger' check {base} --set observers.einstein.d_large=0.5
bad cg_window_reversed 2 'expected [start, end] in s with start <= end' check {base} --set 'observers.cg.window=[1, 0.5]'
bad cg_width_zero 2 "'width' in observers[6]" check {base} --set observers.cg.width=0
bad cg_cells_one 2 "'cells' in observers[6]" check {base} --set observers.cg.cells=1
bad cg_radius_zero 2 "'radius' in observers[6]" check {base} --set observers.cg.radius=0
bad cg_phi_min_negative 2 "'phi_min'" check {base} --set observers.cg.phi_min=-1
bad cg_direction_unknown 2 "'direction' in observers[6]" check {base} --set observers.cg.direction=up
bad cg_r_exclude_whole_grid 2 'leaves no cell inside the grid' check {base} --set observers.cg.r_exclude=1
bad diffusion_red_fraction_zero 2 "'red_fraction'" check {base} --set observers.diffusion_model.red_fraction=0
bad diffusion_red_fraction_two 2 "'red_fraction'" check {base} --set observers.diffusion_model.red_fraction=2
bad diffusion_sampling_unknown 2 "'model_sampling'" check {base} --set observers.diffusion_model.model_sampling=mean
bad diffusion_fit_end_zero 2 "'fit_end'" check {base} --set observers.diffusion_model.fit_end=0
bad diffusion_lacey_of_other_kind 2 "'lacey: cg' names no lacey observer" check {base} --set observers.diffusion_model.lacey=cg
bad diffusion_dispersion_of_other_kind 2 "'dispersion' names 'lacey_axial'" check {base} --set 'observers.diffusion_model.dispersion=[lacey_axial]'
bad power_every_and_interval 2 "not both in observers[7] (power_draw)" check {base} --set observers.power_draw.every=0
bad power_static_geometry 2 "geometry 'vessel' does not move" check {base} --set observers.power_draw.geometry=vessel
bad progress_tty_interval_zero 2 "'tty_interval'" check {base} --set 'observers=[{model: progress, tty_interval: 0}]'
bad progress_log_interval_negative 2 "'log_interval'" check {base} --set 'observers=[{model: progress, log_interval: -1}]'
bad energy_every_zero 2 "'every' in observers[0] (energy)" check {base} --set 'observers=[{model: energy, every: 0}]'
bad packing_without_radius 2 "missing required key 'cylinder_radius'" check {base} --set 'observers=[{model: packing_fraction}]'
bad packing_density_zero 2 "'bulk_density'" check {base} --set 'observers=[{model: packing_fraction, cylinder_radius: 0.03, bulk_density: 0}]'
bad h5md_compression_ten 2 "'compression'" check {base} --set observers.h5md_writer.compression=10
bad h5md_subset_unknown 2 "'subset'" check {base} --set observers.h5md_writer.subset=some
bad h5md_d_large_zero 2 "'d_large' in observers[8]" check {base} --set observers.h5md_writer.subset=large --set observers.h5md_writer.d_large=0
bad h5md_xdmf_not_bool 2 "'xdmf'" check {base} --set observers.h5md_writer.xdmf=perhaps
bad h5md_file_dot 2 'expected a file name' check {base} --set observers.h5md_writer.file=.
bad h5md_group_empty 2 "'group' in observers[8]" check {base} --set "observers.h5md_writer.group=''"
bad h5md_label_time_negative 2 "'label_time'" check {base} --set observers.h5md_writer.label_time=-1
bad h5md_label_range_reversed 2 "'label_split_range'" check {base} --set 'observers.h5md_writer.label_split_range=[0.04, 0]'
bad observer_names_twice 2 "two observers named 'lacey_axial'" check {base} --set observers.cg.name=lacey_axial
bad observer_two_writers 2 "two observers named 'h5md_writer'" check {base} --set 'observers.0={model: h5md_writer, interval: 0.05}'
bad observer_name_empty 2 'an observer needs a non-empty name' check {base} --set "observers.cg.name=''"
bad observer_name_slash 2 'an observer needs a non-empty name without' check {base} --set "observers.cg.name=a/b"
bad observers_scalar 2 "'observers' in the top level from --set 'observers=3'" check {base} --set observers=3
bad observer_without_model 2 "missing required key 'model' (observer plugin name)" check {base} --set 'observers.cg={interval: 0.1}'
bad checks_memory_unknown 2 "'memory'" check {base} --set checks.memory=maybe
bad checks_every_zero 2 "'every' in checks" check {base} --set checks.every=0
bad checks_warn_overlap_zero 2 "'warn_overlap'" check {base} --set checks.warn_overlap=0
bad checks_speed_factor_one 2 "'max_speed_factor'" check {base} --set checks.max_speed_factor=1
bad checks_unknown_key 2 "unknown key 'abort_overlpa' in checks" check {base} --set checks.abort_overlpa=1
bad checks_phase_unnamed 2 'a phase needs a non-empty name' check {base} --set "checks.phases=[{name: '', until: 0.1}]"
bad checks_phase_twice 2 "phase 'a' is named twice" check {base} --set 'checks.phases=[{name: a, until: 0.1}, {name: a}]'
bad checkpoint_wall_minutes_negative 2 "'wall_minutes'" check {base} --set checkpoint.wall_minutes=-1
bad checkpoint_at_end_not_bool 2 "'at_end'" check {base} --set checkpoint.at_end=maybe

# ---- checkpoints and trajectories -------------------------------------------------------------
bad restart_missing 2 'none.h5' run {base} --out {tmp}/o --restart {tmp}/none.h5
bad restart_not_hdf5 2 'not_checkpoint.h5' run {base} --out {tmp}/o --restart {files}/not_checkpoint.h5
bad analyze_missing_trajectory 2 'does not exist' analyze {tmp}/none.h5 --config {base}
bad analyze_not_hdf5 2 'not_checkpoint.h5' analyze {files}/not_checkpoint.h5 --config {base}

# ---- study files ------------------------------------------------------------------------------
bad study_missing_file 2 'cannot read the study file' study {tmp}/none.yaml --table-only
bad study_missing_base 2 'does not exist' study {files}/study_missing_base.yaml --table-only --out {tmp}/s
bad study_axis_scalar 2 'axes.rpm must be a non-empty list' study {files}/study_axis_scalar.yaml --table-only --out {tmp}/s
bad study_unknown_key 2 "unknown key 'frobnicate'" study {files}/study_unknown_key.yaml --table-only --out {tmp}/s
bad study_unknown_axis 2 "'{rmp}' is not an axis" study {files}/study_unknown_axis.yaml --table-only --out {tmp}/s
bad study_bad_value 2 'case rpm-5' study {files}/study_bad_value.yaml --table-only --out {tmp}/s
bad study_bad_name 2 "'study' must be a name" study {files}/study_bad_name.yaml --table-only --out {tmp}/s
bad study_code_injection 2 "rpm" study {files}/study_code_injection.yaml --table-only --out {tmp}/s
bad study_cores_zero 2 '--cores 0' study {files}/study_unknown_key.yaml --cores 0

# ---- data files (placement: file) -------------------------------------------------------------
bad data_negative_diameter 2 'diameter -0.003 m of atom 1' check {files}/data_scene.yaml
bad data_zero_diameter 2 'diameter 0 m of atom 1' check {files}/data_scene.yaml --set particles.0.file=zero_diameter.data
bad data_tiny_diameter 2 'at least 1e-7 m' check {files}/data_scene.yaml --set particles.0.file=tiny_diameter.data
bad data_duplicate_id 2 'atom id 1 appears twice (also on line 7)' check {files}/data_scene.yaml --set particles.0.file=duplicate_id.data
bad data_header_count 2 'the header says 5 atoms, the Atoms section has 2 rows' check {files}/data_scene.yaml --set particles.0.file=header_count.data
bad data_wrong_density 2 'differs from the species density' check {files}/data_scene.yaml --set particles.0.file=wrong_density.data
bad data_nan_position 2 "nan_position.data:7: expected 'id type diameter density x y z'" check {files}/data_scene.yaml --set particles.0.file=nan_position.data
bad data_short_row 2 "expected 'id type diameter density x y z'" check {files}/data_scene.yaml --set particles.0.file=short_row.data
bad data_unknown_velocity 2 'velocity of unknown atom id 7' check {files}/data_scene.yaml --set particles.0.file=unknown_velocity.data
bad data_no_atoms 2 "no 'Atoms' rows" check {files}/data_scene.yaml --set particles.0.file=no_atoms.data
bad data_same_position 2 'atom id 1 (line 7) and atom id 2 (line 8) overlap by 4 R*' check {files}/data_scene.yaml --set particles.0.file=same_position.data
bad data_two_types 2 'two_types.data:8: atom 2 has type 2, the atom on line 7 type 1: the file holds several atom types; give each its own particles group with atom_type: N' check {files}/data_scene.yaml --set particles.0.file=two_types.data
bad data_type_absent 2 'no atoms of type 3 in data file' check {files}/data_scene.yaml --set particles.0.file=two_types.data --set particles.0.atom_type=3
bad data_huge_velocity 2 'huge_velocity.data:13: atom 2 has velocity (1e+300, 0, 0) m/s' check {files}/data_scene.yaml --set particles.0.file=huge_velocity.data
bad initial_velocity_huge 2 'velocity' check {base} --set 'particles.0.velocity=[1e300, 0, 0]'
bad region_cylinder_zero 2 'cylinder_radius' check {base} --set particles.0.region.cylinder_radius=0
bad lacey_split_nan_word 2 "a number, got 'nan'" check {base} --set observers.lacey_axial.split=nan
bad lacey_split_dotnan 2 "expected a finite number, got '.nan'" check {base} --set observers.lacey_axial.split=.nan
bad lacey_split_junk 2 "expected midplane | mass_median | a number, got '0.07abc'" check {base} --set observers.lacey_axial.split=0.07abc
bad h5md_label_split_junk 2 "got '0.07abc'" check {src}/configs/examples/trajectory_box.yaml --set observers.0.label_split=0.07abc
bad h5md_labels_twice 2 "the labels come from the scene's labeller (mixing_labels)" check {src}/configs/hsbr/demo.yaml --set observers.h5md_writer.label_time=3.0
bad labeller_time_missing 2 "'time'" check {src}/configs/hsbr/demo.yaml --set "observers.labels={model: mixing_labels, name: labels}"
bad data_missing_file 2 'cannot open data file' check {files}/data_scene.yaml --set particles.0.file=nothere.data
bad data_is_directory 2 'not a regular file' check {files}/data_scene.yaml --set particles.0.file=.
bad data_atom_behind_wall 2 'atom id 2 at (0.01, 0, -0.01) m lies behind a wall' check {files}/data_scene.yaml --set particles.0.file=behind_wall.data
bad data_atom_straddles_wall 2 'atom id 2 at (0.01, 0, 0.0005) m overlaps a wall (0) by 0.75 R' check {files}/data_scene.yaml --set particles.0.file=straddles_wall.data
bad data_negative_id 2 'atom id -2 and type 1 must be positive' check {files}/data_scene.yaml --set particles.0.file=negative_id.data
bad data_negative_density 2 'density -650 differs from the species density' check {files}/data_scene.yaml --set particles.0.file=negative_density.data
bad data_header_trillion 2 'the header says 1000000000000 atoms' check {files}/data_scene.yaml --set particles.0.file=huge_header.data
bad data_empty_file 2 "no 'Atoms' rows" check {files}/data_scene.yaml --set particles.0.file=empty.data
bad data_binary_garbage 2 "no 'Atoms' rows" check {files}/data_scene.yaml --set particles.0.file=garbage.data
bad data_short_velocity_row 2 "expected 'id vx vy vz wx wy wz'" check {files}/data_scene.yaml --set particles.0.file=short_velocity.data
bad data_infinite_diameter 2 "inf_diameter.data:7" check {files}/data_scene.yaml --set particles.0.file=inf_diameter.data
bad data_position_overflow 2 "overflow_position.data:8" check {files}/data_scene.yaml --set particles.0.file=overflow_position.data

# ---- schedules and sizes ----------------------------------------------------------------------
bad t_label_after_end 2 "has t_label = 100 s, at or after the end of the run" check {base} --set observers.lacey_axial.t_label=100
bad t_label_after_end_cg 2 "observer 'cg' has t_label = 2 s" check {base} --set observers.cg.t_label=2
bad t_label_after_end_tracked 2 "observer 'einstein' has t_label = 9 s" check {base} --set observers.einstein.t_label=9
bad average_from_after_end 2 "has average_from = 100 s" check {base} --set observers.power_draw.average_from=100
bad interval_below_dt 2 "shorter than the time step" check {base} --set observers.lacey_axial.interval=1e-9
bad cg_cells_huge 2 "'cells'" check {base} --set observers.cg.cells=100000
bad lacey_axial_bins_huge 2 "'bins'" check {base} --set observers.lacey_axial.bins=1000000000
bad count_and_mass 2 'give exactly one of count, mass' check {base} --set particles.0.count=100

# ---- checkpoints written here -----------------------------------------------------------------
ck="$work/ckpt"
"$gmix" run "$base" --set time.end=0.45 --set checkpoint.at_end=true --out "$ck" --threads 1 >"$work/ckpt.log" 2>&1
head -c 2000 "$ck/checkpoint.h5" >"$work/truncated.h5"
cp "$ck/results.h5" "$work/results_as_checkpoint.h5"
bad restart_truncated 2 'truncated.h5' run {base} --out {tmp}/o --restart "$work/truncated.h5"
bad restart_results_file 2 'is not a gmix checkpoint' run {base} --out {tmp}/o --restart "$work/results_as_checkpoint.h5"
bad restart_other_config 2 'written with another configuration' run {base} --out {tmp}/o --set seed=2 --restart "$ck/checkpoint.h5"
bad restart_other_dt 2 'add --restart-force' run {base} --out {tmp}/o --set time.dt=2e-5 --restart "$ck/checkpoint.h5"
bad restart_past_end 2 'at or past the end of this run' run {base} --out {tmp}/o --set time.end=0.42 --restart "$ck/checkpoint.h5"
bad restart_directory 2 "$ck" run {base} --out {tmp}/o --restart "$ck"
bad analyze_results_file 2 'not an H5MD trajectory' analyze "$ck/results.h5" --config {base}
bad analyze_truncated 2 'truncated.h5' analyze "$work/truncated.h5" --config {base}
bad plot_checkpoint 2 'gmix plot' plot "$work/truncated.h5"
bad study_threads_zero 2 "'threads' must be a whole number >= 1" study {files}/study_threads_zero.yaml --table-only --out {tmp}/s
bad study_slurm_unknown 2 'unknown key slurm.queue' study {files}/study_slurm_unknown.yaml --table-only --out {tmp}/s
bad study_keep_list 2 "'keep' must name a folder" study {files}/study_keep_list.yaml --table-only --out {tmp}/s
bad study_keep_file 2 "is a file: name a folder" study {src}/configs/examples/study_tiny.yaml --table-only --out {tmp}/s --keep {files}/study_keep_list.yaml
bad study_protocol_windows 2 'protocol.windows must list production windows' study {files}/study_protocol_windows.yaml --table-only --out {tmp}/s
bad study_protocol_where 2 'protocol.where.fill is not an axis' study {files}/study_protocol_where.yaml --table-only --out {tmp}/s
bad study_matrix_axis 2 'matrix[0].fill is not an axis' study {files}/study_matrix_axis.yaml --table-only --out {tmp}/s
bad study_figure_errors 2 "figures.errors = 'seed': use seeds" study {files}/study_figure_errors.yaml --table-only --out {tmp}/s
bad study_throughput_zero 2 'throughput.particle_steps_per_second must be > 0' study {files}/study_throughput_zero.yaml --table-only --out {tmp}/s
bad study_no_axes 2 "'axes' must map each axis name" study {files}/study_no_axes.yaml --table-only --out {tmp}/s
bad study_figures_x 2 "figures[1].x = 'speed' is not an axis" study {files}/study_figures_x.yaml --table-only --out {tmp}/s
bad study_div_zero 2 "'10 / 0' cannot be evaluated (division by zero)" study {files}/study_div_zero.yaml --table-only --out {tmp}/s
bad study_bad_yaml 2 'not valid YAML' study {files}/study_bad_yaml.yaml --table-only --out {tmp}/s
bad study_slurm_and_profile 2 'not both' study {files}/study_unknown_key.yaml --slurm --profile x
bad study_power_hang 2 "exponent 1e+10 is larger than 64" study {files}/study_power_hang.yaml --table-only --out {tmp}/s
bad study_repeated_value 2 'axes.rpm lists 40 twice: every value of an axis must be different' study {files}/study_repeated_value.yaml --table-only --out {tmp}/s
bad study_million_cases 2 'the axes give 1000000 cases, more than --max-cases 1000' study {files}/study_million.yaml --table-only --out {tmp}/s
bad study_max_cases 2 'the axes give 200 cases, more than --max-cases 100' study {files}/study_many_cases.yaml --table-only --out {tmp}/s --max-cases 100
bad study_max_cases_zero 2 '--max-cases 0: give a whole number >= 1' study {files}/study_many_cases.yaml --table-only --max-cases 0
bad study_file_to_run 2 'this is a study file (it has study:, base: and axes:), not a scene; run it with: gmix study' run {src}/configs/examples/study_tiny.yaml --out {tmp}/o
bad study_file_to_check 2 'run it with: gmix study' check {src}/configs/examples/study_tiny.yaml
bad plot_bad_times 2 '--times expects numbers' plot "$ck/results.h5" --times soon --out {tmp}/p

# ---- damaged checkpoints and trajectories (copies of the good ones, one thing broken) -------
mkdir -p "$work/damaged"
/usr/bin/python3 "$src/tests/bad-input/damage.py" "$ck/checkpoint.h5" "$ck/trajectory.h5" "$work/damaged" >"$work/damage.log" 2>&1
d="$work/damaged"
restart() { bad "$1" 2 "$2" run {base} --out {tmp}/o --set time.end=0.6 --restart "$d/$1.h5"; }
restart ck_missing_x "checkpoint record 'particles/x': missing"
restart ck_short_x "'particles/x': 788 entries, expected 790"
restart ck_nan_x 'has a non-finite position, velocity or force'
restart ck_negative_radius 'has radius -0.001 m'
restart ck_species_range 'has species 7, the config has 1 species'
restart ck_duplicate_id 'a particle id appears twice'
restart ck_contact_index 'joins particles 0 and 999999 of 790'
restart ck_contact_short 'candidate columns of different lengths'
restart ck_format "cannot read record 'meta/format'"
restart ck_no_meta 'is not a gmix checkpoint'
restart ck_text_as_number "cannot read record 'scene/dt'"
restart ck_no_observers "restoring observer 'lacey_axial'"
analyze() { bad "$1" 2 "$2" analyze "$d/$1.h5" --config {files}/analysis.yaml --out {tmp}/a; }
analyze traj_no_position 'has no /particles/all/position'
analyze traj_no_particles 'not an H5MD trajectory'
analyze traj_nan_position 'frame 1 (t = 0.04999'
analyze traj_time_backwards 'frame times must increase; frame 2'
analyze traj_step_overflow 'frame step numbers must be >= 0 and increase; frame 0 has step -9223372036854775808'
analyze traj_short_radius 'has shape [11, 789], expected [11 frames, 790 particles]'
analyze traj_zero_radius 'radius 0 m (file damaged?)'
analyze traj_duplicate_id 'particle id 0 appears twice (file damaged?)'
analyze traj_two_groups "holds the particle groups large, small and none is 'all'"
bad analyze_unknown_reader 2 "--reader: no trajectory reader 'lammps_dump'; valid readers: h5md" analyze "$ck/trajectory.h5" --config {files}/analysis.yaml --reader lammps_dump --out {tmp}/a
bad analyze_with_run_config 2 "offline analysis takes the times of the trajectory's frames" analyze "$ck/trajectory.h5" --config {base} --out {tmp}/a

# ---- resource bombs and plugin files ----------------------------------------------------------
head -c 17000000 /dev/zero | tr '\0' ' ' >"$work/huge.yaml"
{ echo 'a: &a ["x","x","x","x","x","x","x","x","x"]'; for k in b c d e f g h i; do echo "$k: &$k [*a,*a,*a,*a,*a,*a,*a,*a,*a]" | sed "s/\*a/*$(echo abcdefgh | cut -c$(( $(echo bcdefghi | grep -bo $k | cut -d: -f1) + 1 )))/g"; done; echo 'time: {dt: 1e-5, end: 1}'; } >"$work/alias_bomb.yaml"
{ for k in $(seq 2000); do printf '['; done; for k in $(seq 2000); do printf ']'; done; echo; } >"$work/deep.yaml"
bad config_too_large 2 'MiB' check "$work/huge.yaml"
bad config_alias_bomb 2 'alias_bomb.yaml' check "$work/alias_bomb.yaml"
bad config_deep_nesting 2 'the YAML nesting is too deep' check "$work/deep.yaml"
{ for k in $(seq 2500); do printf '%*sa:\n' $k ''; done; printf '%*s1\n' 2501 ''; } >"$work/deep_map.yaml"
bad config_deep_map 2 'the YAML nesting is too deep' check "$work/deep_map.yaml"
bad time_steps_absurd 2 'more than 1e12, which no run finishes' check {base} --set time.steps=9223372036854775807 --set time.end=null
bad plugin_missing 2 'nothere.so' check {base} --set 'plugins=[nothere.so]'
bad plugin_not_elf 2 'garbage.so' check {base} --set 'plugins=[{files}/garbage.so]'
bad plugins_not_list 2 "plugin file" check {base} --set 'plugins=3'
bad plugin_null_components 2 'declares 3 components but gives no component list' check {base} --set 'plugins=[{abi}/libgmix_nullcomp.so]'
bad plugin_no_entry 2 "does not export 'gmix_plugin_entry'" check {base} --set 'plugins=[{abi}/libgmix_noentry.so]'
bad plugin_other_abi 2 'was built for gmix plugin ABI 999' check {base} --set 'plugins=[{abi}/libgmix_wrongabi.so]'
bad plugin_other_build 2 'plugin build-id mismatch' check {base} --set 'plugins=[{abi}/libgmix_wrongbuild.so]'
bad plugin_text_file 2 'cannot be loaded as a shared library' check {base} --set 'plugins=[{abi}/libgmix_text.so]'
bad plugin_duplicate_component 2 "duplicate observer 'dup_obs'" check {base} --set 'plugins=[{abi}/libgmix_dup_a.so, {abi}/libgmix_dup_b.so]'
bad plugin_directory 2 'Is a directory' check {base} --set 'plugins=[{abi}]'
bad plugin_constructor_throws 2 'failed to construct' check {base} --set 'plugins=[{abi}/libgmix_thrower.so]' --set 'observers=[{model: thrower}]'
bad plugin_key_misspelt 2 "did you mean 'alpha'?" check {base} --set 'plugins=[{abi}/libgmix_strict.so]' --set 'observers=[{model: strict, alpah: 1}]'
bad plugin_model_not_loaded 2 "unknown observer model 'thrower'" check {base} --set 'observers=[{model: thrower}]'
# ---- good input that must not be refused --------------------------------------------------------
# a study whose only axis is the seed (replicates of one case) runs to its table and groups
# (the three replicates' mean and spread) and a figures page without figure sets
n=$((n + 1))
if (cd "$work" && timeout -s KILL 300 "$gmix" study "$files/study_seed_only.yaml" --cores 2 \
      --out "$work/seeds" >"$work/seeds.out" 2>&1) && grep -q "3 cases" "$work/seeds.out" &&
   [ -s "$work/seeds/figures/index.html" ] && grep -q '^3,' "$work/seeds/groups.csv"; then
  pass=$((pass + 1))
else
  fail=$((fail + 1))
  echo "FAILED study_seed_only: a seed-only study was refused"
  tail -3 "$work/seeds.out" | sed 's/^/    /'
fi
# a few particles in a 2e6 m box run (the cell grid is bounded by the particles, not the box)
n=$((n + 1))
if (cd "$work" && timeout -s KILL 60 "$gmix" run "$files/huge_box.yaml" --out "$work/huge_box" \
      >"$work/huge_box.out" 2>&1) && grep -q "finished" "$work/huge_box.out"; then
  pass=$((pass + 1))
else
  fail=$((fail + 1))
  echo "FAILED huge_box: 50 particles in a 2e6 m box did not run"
  tail -3 "$work/huge_box.out" | sed 's/^/    /'
fi
