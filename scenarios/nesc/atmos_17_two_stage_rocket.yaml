# NESC check case 17: two-stage rocket to orbit (NASA/TM-2015-218675; the case's README.html and
# reference data in ../shared/reference/nesc). An open-loop, unguided gravity turn: stage 1 burns
# to depletion, a 96.79 s coast, staging (the moment reference centre moves forward), stage 2
# burns to depletion. The vehicle is NASA's three DAVE-ML (AIAA S-119) files, unchanged.
name: atmos_17_two_stage_rocket
description: "Two stages to orbit from the equator, heading east, pitched 55.22 deg: aero, propulsion and mass properties from S-119 files."
earth:            # WGS84 ellipsoid, J2 gravitation, rotating (CASES.md constants = defaults)
  shape: ellipsoid
  gravity: j2
  rotating: true
atmosphere:
  model: us76     # the full US Standard Atmosphere 1976, as the case asks
simulation:
  step_s: 0.001
  record_period_s: 0.1
  end_time_s: 200.0   # the reference's span; stage 2 burns out at 195.4 s
initial:
  lat_deg: 0.0
  lon_deg: 0.0
  alt_m: 0.0                          # the centre of mass at sea level
  velocity_ned_mps: [0.0, 0.017385, -0.025037]   # 0.1 ft/s along body x
  psi_deg: 90.0                       # heading east
  theta_deg: 55.22
  body_rates_degps: [0.0, 0.0, 0.0]
  body_rates_frame: earth             # no rotation wrt the launch site
vehicle:
  model: daveml
  aero_file: nesc/two_stage/twostage_aero.dml
  propulsion_file: nesc/two_stage/twostage_prop.dml
  inertia_file: nesc/two_stage/twostage_inertia.dml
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
