# The paper's test case (Zipfel 2014, sec. 5): the Small Launch Vehicle from Vandenberg AFB into
# a 6 470 000 m radius at 6600 m/s inertial speed and 1 deg flight path angle, with no system
# errors, no wind and no turbulence. Stage 1 flies its gravity turn on its TVC nozzle; linear
# tangent guidance steers stages 2 and 3, which their nozzles point (the RCS keeps roll and
# the coasts), and cuts the engine off. Numbers from ../shared/reference/rocket6g/input_insertion.asc.
name: slv_insertion_ideal
description: "SLV insertion from Vandenberg under LTG, ideal: no sensor errors, no wind"

earth:
  shape: ellipsoid          # WGS84 (the original's flattening typo is not reproduced)
  gravity: j2
  rotating: true
atmosphere:
  model: us76
wind:
  model: none

simulation:
  step_s: 0.001
  record_period_s: 0.1
  end_time_s: 200.0
  stop_at_ground: true

initial:                    # deck: lonx, latx, alt, dvbe, psibdx, thtbdx, phibdx
  lat_deg: 34.68
  lon_deg: -120.49
  alt_m: 100.0
  velocity_ned_mps: [0.0, 0.0, -1.0]   # 1 m/s up, along the vertical body axis
  psi_deg: -83.0
  theta_deg: 90.0
  phi_deg: 0.0
  body_rates_degps: [0.0, 0.0, 0.0]
  body_rates_frame: earth

vehicle:
  model: slv
  aero_deck: slv/aero_deck.yaml
  ref_area_m2: 3.243        # refa
  ref_length_m: 2.032       # refd
  nozzle_station_m: 16.84   # parm, nozzle gimbal from the nose
  alpha_limit_deg: 20.0     # alplimx
  load_limit_g: 5.0         # alimitx
  tvc:                      # second-order nozzle (mtvc 2)
    natural_frequency_radps: 100.0
    damping: 0.7
    limit_deg: 10.0
    rate_limit_degps: 200.0
    gain: 1.0
  stages:
    - aero_config: slv3     # three stages at launch
      gross_mass_kg: 48984
      fuel_mass_kg: 31175
      # The deck's spi as the vacuum Isp, the sea-level one from a 1.2 m nozzle exit (256.5 s;
      # docs/scenarios.md, "Motor performance"). The thrust rises in 0.2 s and tails off in
      # 0.5 s, the curve stretched to the fuel (docs/scenarios.md, "Thrust curves": a longer
      # tail-off at 110 kPa loses the unstable stack).
      isp_vacuum_s: 279.2
      nozzle_exit_area_m2: 1.131
      fuel_flow_kgps: 514.1
      thrust_curve: [{time_s: 0, fraction: 0}, {time_s: 0.2, fraction: 1},
                     {time_s: 60.5, fraction: 1}, {time_s: 61, fraction: 0}]
      xcg_full_m: 10.53
      xcg_empty_m: 6.76
      roll_moi_full_kgm2: 21.94e3
      roll_moi_empty_kgm2: 6.95e3
      trans_moi_full_kgm2: 671.62e3
      trans_moi_empty_kgm2: 158.83e3
      xcg_ref_m: 8.6435
      rcs_roll_moment_max_nm: 100
      # Two 500 N thrusters at 2 m, as stage 3 (the deck's 200 kN m is no RCS; the nozzle steers
      # the burning stages, docs/scenarios.md "Nozzle steering").
      rcs_pitch_yaw_moment_max_nm: 2000
    - aero_config: slv2
      gross_mass_kg: 15490
      fuel_mass_kg: 9552
      isp_vacuum_s: 285       # a 1.0 m exit; rise 0.1 s (it lights at 55 kPa), tail-off 2 s
      nozzle_exit_area_m2: 0.785
      fuel_flow_kgps: 189.1
      thrust_curve: [{time_s: 0, fraction: 0}, {time_s: 0.1, fraction: 1},
                     {time_s: 48.5, fraction: 1}, {time_s: 50.5, fraction: 0}]
      xcg_full_m: 5.91
      nozzle_station_m: 9.45  # estimated: at 16.84 / 10.53 of its full centre of mass, as stage 1
      xcg_empty_m: 4.17
      roll_moi_full_kgm2: 5.043e3
      roll_moi_empty_kgm2: 2.047e3
      trans_moi_full_kgm2: 51.91e3
      trans_moi_empty_kgm2: 15.53e3
      xcg_ref_m: 5.0384
      rcs_roll_moment_max_nm: 100
      rcs_pitch_yaw_moment_max_nm: 2000     # the deck's 200 kN m for stage 2, likewise
    - aero_config: slv1     # the original read slv2's axial tables here (MODELS.md 12 item 8)
      gross_mass_kg: 5024
      fuel_mass_kg: 3291
      isp_vacuum_s: 284       # a 0.6 m exit; rise 0.2 s, tail-off 2 s (guidance cuts it off before)
      nozzle_exit_area_m2: 0.283
      fuel_flow_kgps: 44.77
      thrust_curve: [{time_s: 0, fraction: 0}, {time_s: 0.2, fraction: 1},
                     {time_s: 71.5, fraction: 1}, {time_s: 73.5, fraction: 0}]
      xcg_full_m: 3.65
      nozzle_station_m: 5.84  # estimated likewise (docs/scenarios.md)
      # Thrust termination at cut-off: the chamber vented, the thrust decays (docs/scenarios.md,
      # "Thrust termination": 0.03 s, a residual of about 1.9 m/s, an estimate).
      termination_time_constant_s: 0.03
      xcg_empty_m: 2.85
      roll_moi_full_kgm2: 1.519e3
      roll_moi_empty_kgm2: 0.486e3
      trans_moi_full_kgm2: 5.158e3
      trans_moi_empty_kgm2: 2.394e3
      xcg_ref_m: 3.2489
      rcs_roll_moment_max_nm: 100
      rcs_pitch_yaw_moment_max_nm: 2000

control:                    # period_s: the integration step (simulation.step_s)
  autopilot:                # acceleration autopilots, pitch and yaw
    zeta_pitch: 1.0         # zaclp
    zeta_yaw: 1.0           # zacly
    freq_factor_pitch: 0.5  # factwaclp
    freq_factor_yaw: 0.5    # factwacly
    delta_limit_deg: 10.0   # delimx, drlimx
  rcs:
    dead_zone_deg: 0.4
    hysteresis_deg: 0.1
    lead_time_s: 1.0        # rcs_tau
    thrusters:              # hydrazine thrusters as hardware (docs/scenarios.md, "RCS thrusters")
      min_on_time_s: 0.02   # a solenoid thruster's minimum on-time
      valve_delay_s: 0.01   # its valve's opening and closing response
      isp_s: 220            # hydrazine monopropellant, pulsing
      roll_arm_m: 1.0       # at the skin (reference diameter 2.032 m)
      pitch_yaw_arm_m: 2.0
  gravity_turn:             # the vehicle rises vertically until it has cleared a 20 m tower
    pad_clearance_m: 20     # (it is 17 m long), then kicks (docs/ascent.md, "Pad clearance")
    kick_pitch_deg: 60      # a pitch given
    optimise: true          # and the optimiser asked to choose it
  nozzle_steering:          # the burning stages are pointed by their nozzles in pitch and yaw
    bandwidth_radps: 10     # (the kick and guidance's thrust direction); the RCS keeps roll and
    damping: 0.7            # flies the coasts (docs/scenarios.md, "Nozzle steering")
    integral_time_s: 5

envelope:                   # besides the SLV's own limits (docs/scenarios.md, "Envelope")
  axial_load_limit_g: 10    # an assumed structural limit of this class of solid launcher

flight:                     # at lift-off: stage 1 burns and flies its gravity turn: the nozzle
  ignite_stage: 1           # kicks it over, then flies zero lift in the launch plane;
  control: gravity_turn     # the kick's pitch is designed before flight (docs/ascent.md)

guidance:                   # linear tangent guidance of stages 2 and 3 (mguide 5)
  period_s: 0.01            # ltg_step
  target:
    radius_m: 6470000.0     # dbi_desired
    inertial_speed_mps: 6600.0   # dvbi_desired
    flight_path_angle_deg: 1.0   # thtvdx_desired (here: of the inertial velocity)
  stages:                   # on the guidance clock, which starts at stage-2 ignition: stage 2's
                            # curve burns 51.59 s, then 1 s to stage 3's ignition; stage 3's 74.63 s
    - {exhaust_velocity_mps: 2795.0, characteristic_time_s: 81.9, burnout_epoch_s: 52.59}
    - {exhaust_velocity_mps: 2785.0, characteristic_time_s: 112.2, burnout_epoch_s: 127.21}
  ignition_delay_s: 0.1     # delay_ignition
  min_accel_mps2: 3.0       # amin
  turn_rate_limit_radps: 0.03   # the deck's lamd_limit 0.01 saturates on feasible targets (deviation 39)
  cutoff_lead_s: 0.03       # the termination's nominal residual, anticipated (docs/scenarios.md)
  epochs_from_ignitions: true   # the stage model restarts at each ignition (docs/deviations.md 47)
  # The attitude control bounds the thrust direction's angle from the air-relative velocity
  # while the air matters, continuously, and slews it at a limited rate (docs/deviations.md 41).
  steering_bound:
    qbar_alpha_max_kpa_deg: 150   # q-bar x angle
    alpha_max_deg: 18             # the angle itself, up to release_qbar_pa; as 1/q-bar below it
    release_qbar_pa: 1000
    slew_rate_max_degps: 5

sequence:
  - name: stage1_burnout    # the RCS holds the attitude through the coast (deviation 34)
    when: {burnout: true}
    set: {control: rcs_attitude, hold_attitude: true}
  - name: stage1_jettison   # the spent stage is dropped 0.1 s after its thrust has tailed off
    when: {after_previous_s: 0.1}
    set: {separate_stage: 1}
  - name: stage2_ignition   # LTG steers, the nozzle turns the vehicle. A short coast, 0.2 s in
    when: {after_previous_s: 0.1}   # all: the unstable stack at 50-100 kPa diverges faster
                                    # than a 2 kN m RCS holds it (docs/scenarios.md)
    set: {ignite_stage: 2, control: rcs_thrust_direction, hold_attitude: true,
          start_guidance: true, rcs_dead_zone_deg: 0.05, rcs_hysteresis_deg: 0.02}
  - name: stage2_burnout    # the thrust has tailed off
    when: {burnout: true}
    set: {}
  - name: stage2_jettison
    when: {after_previous_s: 0.5}
    set: {separate_stage: 2}
  - name: stage3_ignition   # 1 s after stage 2's burn-out, as the paper's 51.5 s timer left it
    when: {after_previous_s: 0.5}
    set: {ignite_stage: 3}
  - name: insertion         # boost engine cut-off by guidance ends the run
    when: {beco: true}
    set: {end_run: true}
