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

# ---- the config file --------------------------------------------------------------------------
bad yaml_unterminated_quote 2 'unterminated_quote.yaml' check {files}/unterminated_quote.yaml
bad yaml_duplicate_key 2 "duplicate key 'dt'" check {files}/duplicate_key.yaml
bad yaml_two_documents 2 'second YAML document' check {files}/two_documents.yaml
bad yaml_nul_byte 2 'NUL' check {files}/nul_byte.yaml
bad yaml_invalid_utf8 2 'UTF-8' check {files}/invalid_utf8.yaml
bad yaml_empty 2 "missing required block 'time:'" check {files}/empty.yaml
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
bad data_missing_file 2 'cannot open data file' check {files}/data_scene.yaml --set particles.0.file=nothere.data
bad data_is_directory 2 'not a regular file' check {files}/data_scene.yaml --set particles.0.file=.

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
bad study_protocol_windows 2 'protocol.windows must list production windows' study {files}/study_protocol_windows.yaml --table-only --out {tmp}/s
bad study_protocol_where 2 'protocol.where.fill is not an axis' study {files}/study_protocol_where.yaml --table-only --out {tmp}/s
bad study_matrix_axis 2 'matrix[0].fill is not an axis' study {files}/study_matrix_axis.yaml --table-only --out {tmp}/s
bad study_throughput_zero 2 'throughput.particle_steps_per_second must be > 0' study {files}/study_throughput_zero.yaml --table-only --out {tmp}/s
bad study_no_axes 2 "'axes' must map each axis name" study {files}/study_no_axes.yaml --table-only --out {tmp}/s
bad study_div_zero 2 "'10 / 0' cannot be evaluated (division by zero)" study {files}/study_div_zero.yaml --table-only --out {tmp}/s
bad study_bad_yaml 2 'not valid YAML' study {files}/study_bad_yaml.yaml --table-only --out {tmp}/s
bad study_slurm_and_profile 2 'not both' study {files}/study_unknown_key.yaml --slurm --profile x
bad plot_bad_times 2 '--times expects numbers' plot "$ck/results.h5" --times soon --out {tmp}/p

# ---- resource bombs and plugin files ----------------------------------------------------------
head -c 17000000 /dev/zero | tr '\0' ' ' >"$work/huge.yaml"
{ echo 'a: &a ["x","x","x","x","x","x","x","x","x"]'; for k in b c d e f g h i; do echo "$k: &$k [*a,*a,*a,*a,*a,*a,*a,*a,*a]" | sed "s/\*a/*$(echo abcdefgh | cut -c$(( $(echo bcdefghi | grep -bo $k | cut -d: -f1) + 1 )))/g"; done; echo 'time: {dt: 1e-5, end: 1}'; } >"$work/alias_bomb.yaml"
{ for k in $(seq 2000); do printf '['; done; for k in $(seq 2000); do printf ']'; done; echo; } >"$work/deep.yaml"
bad config_too_large 2 'MiB' check "$work/huge.yaml"
bad config_alias_bomb 2 'alias_bomb.yaml' check "$work/alias_bomb.yaml"
bad config_deep_nesting 2 'deep.yaml' check "$work/deep.yaml"
bad plugin_missing 2 'nothere.so' check {base} --set 'plugins=[nothere.so]'
bad plugin_not_elf 2 'garbage.so' check {base} --set 'plugins=[{files}/garbage.so]'
bad plugins_not_list 2 "plugin file" check {base} --set 'plugins=3'
