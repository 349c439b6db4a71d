# NESC check case 17 as its one published reference, sim 06, flew it (issue 19): the case of
# atmos_17_two_stage_rocket.yaml with the four departures sim 06's time history shows, so that
# what remains between the two is the simulations and not the case definitions. From the CSV
# (Atmos_17_sim_06.csv; docs/scenarios.md):
# - aerodynamic forces and moments of pi 1.5^2 = 7.0686 m^2 (the aero file says 7 m^2): its
#   forces are the file's coefficients times q-bar times 7.0686 m^2 to 6 digits;
# - the atmosphere's seven layers continued at 186.94 K above 86 km (the case: full US76);
# - 0.1 m/s straight up at lift-off (the case: 0.1 ft/s along body x);
# - a moment -1/2 (dJ/dt) w_BE while a stage burns: its moment minus the files' is that to
#   5 digits in stage 2's vacuum burn and within 1 % over stage 1's from 3 s on (an anti-damping
#   term no variable-mass equation has; the files and the case define none).
name: atmos_17_as_sim06
description: "Case 17 with NESC sim 06's departures from the case definition: area 7.0686 m^2, isothermal air above 86 km, 0.1 m/s up at lift-off, -1/2 dJ/dt w moment."
earth:            # WGS84 ellipsoid, J2 gravitation, rotating (CASES.md constants = defaults)
  shape: ellipsoid
  gravity: j2
  rotating: true
atmosphere:
  model: us76
  above_86km: isothermal   # sim 06: 186.94 K from 86 km up
simulation:
  step_s: 0.001
  record_period_s: 0.1
  end_time_s: 200.0
initial:
  lat_deg: 0.0
  lon_deg: 0.0
  alt_m: 0.0
  velocity_ned_mps: [0.0, 0.0, -0.1]  # sim 06: 0.1 m/s straight up
  psi_deg: 90.0
  theta_deg: 55.22
  body_rates_degps: [0.0, 0.0, 0.0]
  body_rates_frame: earth
vehicle:
  model: daveml
  aero_file: nesc/two_stage/twostage_aero.dml
  propulsion_file: nesc/two_stage/twostage_prop.dml
  inertia_file: nesc/two_stage/twostage_inertia.dml
  reference_area_m2: 7.0685834705770345   # sim 06: pi (3 m / 2)^2
  inertia_rate_moment_factor: 0.5         # sim 06: -1/2 dJ/dt w_BE
  stages_dropped_input: rocketHasStaged
  stages:
    - firing_input: stage1firing_flag
      fuel_used_input: stage1fuelConsumed
      fuel_fraction_output: stage1FuelRemainingFrac
    - firing_input: stage2firing_flag
      fuel_used_input: stage2fuelConsumed
      fuel_fraction_output: stage2FuelRemainingFrac
flight:
  ignite_stage: 1
sequence:
  - name: coast           # stage 1 has burned to depletion
    when: {burnout: true}
    set: {}
  - name: staging         # drop stage 1, light stage 2
    when: {after_previous_s: 96.79}
    set: {ignite_stage: 2}
