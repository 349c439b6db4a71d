# Monte Carlo of the orbital mission (rocket6 mc scenarios/slv_orbit_mc.yaml --runs 100): the SLV
# with its kick stage from Cape Canaveral into a 300 km circular orbit inclined 28.5 deg (slv_orbit.yaml,
# docs/orbit.md) with every error and dispersion of slv_insertion_mc.yaml (the Wallops weather
# deck, turbulence, the deck's INS, GPS with its error budget and star tracker, wind, density,
# mass, motors, airframe and timers: their sources are in that file's header), and the kick
# stage's own dispersions below. The transfer and the kick's guidance are designed for the
# nominal vehicle, as its flight software would be; each run flies them with its own draws.
name: slv_orbit_mc
description: "Monte Carlo of the SLV with its kick stage into a 300 km circular orbit: weather deck, turbulence, sensor errors, wind, density, mass and motor dispersions"

earth:
  shape: ellipsoid          # WGS84 (the original's flattening typo is not reproduced)
  gravity: j2
  rotating: true
atmosphere:                 # matmo 2: the weather deck's density, pressure, temperature
  model: table
  file: slv/weather_wallops.yaml
  density_scale: {gauss: {mean: 1.0, sigma: 0.02}}
  density_perturbation: {sigma: 0.01, correlation_altitude_m: 3000}
wind:                       # mwind 2: the deck's speed and direction, lagged by twind
  model: weather_deck
  file: slv/weather_wallops.yaml
  smoothing_time_s: 1.0
  speed_scale: {gauss: {mean: 1.0, sigma: 0.25}}
  direction_offset_deg: {gauss: {mean: 0, sigma: 20}}
  perturbation: {sigma_mps: 2.0, correlation_altitude_m: 1000, top_altitude_m: 30000}
turbulence:                 # mturb 1: the original's Dryden gust
  model: dryden
  sigma_mps: 0.5            # turb_sigma
  length_m: 100.0           # turb_length
  period_s: 0.01

simulation:                 # the fast setting (docs/performance.md, "Campaigns at the fast
  step_s: 0.005             # setting"): 100 runs' insertions within 0.14 m, 0.009 m/s and
  integrator: heun          # 0.0005 deg of 1 ms RK4's, run by run; --step 0.001 --integrator rk4 for those
  record_period_s: 0.1
  end_time_s: 1500.0
  stop_at_ground: true
  seed: 1234

initial:                    # deck: lonx, latx, alt, dvbe, psibdx, thtbdx, phibdx
  lat_deg: 28.5              # Cape Canaveral
  lon_deg: -80.6
  alt_m: 10.0
  velocity_ned_mps: [0.0, 0.0, -1.0]   # 1 m/s up, along the vertical body axis
  theta_deg: 90.0
  phi_deg: 0.0
  body_rates_degps: [0.0, 0.0, 0.0]
  body_rates_frame: earth

vehicle:
  model: slv
  payload_mass_kg: 200      # the ideal maximum to 300 km is 316 kg; the rest is the margin for dispersions (docs/orbit.md)
  aero_deck: slv/aero_deck.yaml
  ref_area_m2: 3.243        # refa
  ref_length_m: 2.032       # refd
  nozzle_station_m: 16.84   # parm, nozzle gimbal from the nose
  alpha_limit_deg: 20.0     # alplimx
  load_limit_g: 5.0         # alimitx
  aero_scale:               # the true airframe off the tables (docs/scenarios.md)
    axial: {gauss: {mean: 1.0, sigma: 0.05}}
    normal: {gauss: {mean: 1.0, sigma: 0.05}}
    pitch_moment: {gauss: {mean: 1.0, sigma: 0.10}}
    pitch_damping: {gauss: {mean: 1.0, sigma: 0.20}}
  tvc:                      # second-order nozzle (mtvc 2)
    natural_frequency_radps: 100.0
    damping: 0.7
    limit_deg: 10.0
    rate_limit_degps: 200.0
    gain: 1.0
  stages:
    - aero_config: slv3     # three stages at launch
      gross_mass_kg: {gauss: {mean: 49179, sigma: 79.9}}   # 48984 + the kick's 195; inert 50, propellant 62.3 kg
      fuel_mass_kg: {gauss_pct: {mean: 31175, sigma_pct: 0.2}}
      # The deck's spi as the vacuum Isp, the sea-level one from a 1.2 m nozzle exit (256.5 s;
      # docs/scenarios.md, "Motor performance"). The thrust rises in 0.2 s and tails off in
      # 0.5 s, the curve stretched to the fuel (docs/scenarios.md, "Thrust curves": a longer
      # tail-off at 110 kPa loses the unstable stack).
      isp_vacuum_s: {gauss_pct: {mean: 279.2, sigma_pct: 0.3}}
      nozzle_exit_area_m2: 1.131
      fuel_flow_kgps: {gauss_pct: {mean: 514.1, sigma_pct: 1}}
      thrust_curve: [{time_s: 0, fraction: 0}, {time_s: 0.2, fraction: 1},
                     {time_s: 60.5, fraction: 1}, {time_s: 61, fraction: 0}]
      xcg_full_m: {gauss: {mean: 10.53, sigma: 0.02}}
      xcg_empty_m: {gauss: {mean: 6.76, sigma: 0.02}}
      roll_moi_full_kgm2: {gauss_pct: {mean: 21.94e3, sigma_pct: 2}}
      roll_moi_empty_kgm2: 6.95e3
      trans_moi_full_kgm2: {gauss_pct: {mean: 671.62e3, sigma_pct: 2}}
      trans_moi_empty_kgm2: 158.83e3
      xcg_ref_m: 8.6435
      # The motor as built (docs/scenarios.md, "The motor as built"): thrust line 0.1 deg, centre
      # of mass 1 mm off the axis, 20 N m of swirl, one sigma each.
      thrust_misalignment_pitch_deg: {gauss: {mean: 0, sigma: 0.1}}
      thrust_misalignment_yaw_deg: {gauss: {mean: 0, sigma: 0.1}}
      cg_offset_y_m: {gauss: {mean: 0, sigma: 0.001}}
      cg_offset_z_m: {gauss: {mean: 0, sigma: 0.001}}
      roll_torque_nm: {gauss: {mean: 0, sigma: 20}}
      rcs_roll_moment_max_nm: 100
      # Two 500 N thrusters at 2 m, as stage 3 (the deck's 200 kN m is no RCS; the nozzle steers
      # the burning stages, docs/scenarios.md "Nozzle steering").
      rcs_pitch_yaw_moment_max_nm: 2000
    - aero_config: slv2
      gross_mass_kg: {gauss: {mean: 15685, sigma: 27.7}}   # 15490 + 195; inert 20, propellant 19.1 kg
      fuel_mass_kg: {gauss_pct: {mean: 9552, sigma_pct: 0.2}}
      isp_vacuum_s: {gauss_pct: {mean: 285, sigma_pct: 0.3}}       # a 1.0 m exit; rise 0.1 s (it lights at 55 kPa), tail-off 2 s
      nozzle_exit_area_m2: 0.785
      fuel_flow_kgps: {gauss_pct: {mean: 189.1, sigma_pct: 1}}
      thrust_curve: [{time_s: 0, fraction: 0}, {time_s: 0.1, fraction: 1},
                     {time_s: 48.5, fraction: 1}, {time_s: 50.5, fraction: 0}]
      xcg_full_m: {gauss: {mean: 5.91, sigma: 0.02}}
      nozzle_station_m: 9.45  # estimated: at 16.84 / 10.53 of its full centre of mass, as stage 1
      xcg_empty_m: {gauss: {mean: 4.17, sigma: 0.02}}
      roll_moi_full_kgm2: {gauss_pct: {mean: 5.043e3, sigma_pct: 2}}
      roll_moi_empty_kgm2: 2.047e3
      trans_moi_full_kgm2: {gauss_pct: {mean: 51.91e3, sigma_pct: 2}}
      trans_moi_empty_kgm2: 15.53e3
      xcg_ref_m: 5.0384
      # The motor as built (docs/scenarios.md, "The motor as built"): thrust line 0.1 deg, centre
      # of mass 1 mm off the axis, 20 N m of swirl, one sigma each.
      thrust_misalignment_pitch_deg: {gauss: {mean: 0, sigma: 0.1}}
      thrust_misalignment_yaw_deg: {gauss: {mean: 0, sigma: 0.1}}
      cg_offset_y_m: {gauss: {mean: 0, sigma: 0.001}}
      cg_offset_z_m: {gauss: {mean: 0, sigma: 0.001}}
      roll_torque_nm: {gauss: {mean: 0, sigma: 20}}
      rcs_roll_moment_max_nm: 100
      rcs_pitch_yaw_moment_max_nm: 2000     # the deck's 200 kN m for stage 2, likewise
    - aero_config: slv1     # the original read slv2's axial tables here (MODELS.md 12 item 8)
      gross_mass_kg: {gauss: {mean: 5219, sigma: 12.0}}    # 5024 + 195; inert 10, propellant 6.6 kg
      fuel_mass_kg: {gauss_pct: {mean: 3291, sigma_pct: 0.2}}
      isp_vacuum_s: {gauss_pct: {mean: 284, sigma_pct: 0.3}}       # a 0.6 m exit; rise 0.2 s, tail-off 2 s (guidance cuts it off before)
      nozzle_exit_area_m2: 0.283
      fuel_flow_kgps: {gauss_pct: {mean: 44.77, sigma_pct: 1}}
      thrust_curve: [{time_s: 0, fraction: 0}, {time_s: 0.2, fraction: 1},
                     {time_s: 71.5, fraction: 1}, {time_s: 73.5, fraction: 0}]
      xcg_full_m: {gauss: {mean: 3.65, sigma: 0.02}}
      nozzle_station_m: 5.84  # estimated likewise (docs/scenarios.md)
      # Thrust termination at cut-off: the chamber vented, the thrust decays (docs/scenarios.md,
      # "Thrust termination": 0.03 s, a residual of about 1.9 m/s, an estimate), its time
      # constant and impulse dispersed 10 % (one sigma).
      termination_time_constant_s: {gauss: {mean: 0.03, sigma: 0.003}}
      termination_impulse_scale: {gauss: {mean: 1.0, sigma: 0.1}}
      xcg_empty_m: {gauss: {mean: 2.85, sigma: 0.02}}
      roll_moi_full_kgm2: {gauss_pct: {mean: 1.519e3, sigma_pct: 2}}
      roll_moi_empty_kgm2: 0.486e3
      trans_moi_full_kgm2: {gauss_pct: {mean: 5.158e3, sigma_pct: 2}}
      trans_moi_empty_kgm2: 2.394e3
      xcg_ref_m: 3.2489
      # The motor as built (docs/scenarios.md, "The motor as built"): thrust line 0.1 deg, centre
      # of mass 1 mm off the axis, 20 N m of swirl, one sigma each.
      thrust_misalignment_pitch_deg: {gauss: {mean: 0, sigma: 0.1}}
      thrust_misalignment_yaw_deg: {gauss: {mean: 0, sigma: 0.1}}
      cg_offset_y_m: {gauss: {mean: 0, sigma: 0.001}}
      cg_offset_z_m: {gauss: {mean: 0, sigma: 0.001}}
      roll_torque_nm: {gauss: {mean: 0, sigma: 20}}
      rcs_roll_moment_max_nm: 100
      rcs_pitch_yaw_moment_max_nm: 2000

    # The kick stage as in slv_orbit.yaml (docs/orbit.md, "The kick stage"), dispersed as a
    # liquid stage: inert mass 2 kg, propellant load 0.5 kg, vacuum Isp 0.5 %, flow (the
    # thrust) 2 %, engineering estimates of a pressure-fed stage's spread; its thrust line
    # 0.1 deg and its centre of mass 1 mm off the axis as the solid stages'.
    - aero_config: slv1
      gross_mass_kg: {gauss: {mean: 195, sigma: 2.06}}   # inert 2 and propellant 0.5 kg
      fuel_mass_kg: {gauss: {mean: 150, sigma: 0.5}}
      isp_vacuum_s: {gauss_pct: {mean: 280, sigma_pct: 0.5}}
      fuel_flow_kgps: {gauss_pct: {mean: 1.4094, sigma_pct: 2}}  # 3870 N / (280 s x g0)
      xcg_full_m: {gauss: {mean: 1.3, sigma: 0.02}}
      xcg_empty_m: {gauss: {mean: 1.1, sigma: 0.02}}
      nozzle_station_m: 2.2
      termination_time_constant_s: 0.02
      roll_moi_full_kgm2: {gauss_pct: {mean: 40, sigma_pct: 2}}
      roll_moi_empty_kgm2: 25
      trans_moi_full_kgm2: {gauss_pct: {mean: 150, sigma_pct: 2}}
      trans_moi_empty_kgm2: 90
      xcg_ref_m: 3.2489
      rcs_roll_moment_max_nm: 20
      rcs_pitch_yaw_moment_max_nm: 100
      thrust_misalignment_pitch_deg: {gauss: {mean: 0, sigma: 0.1}}
      thrust_misalignment_yaw_deg: {gauss: {mean: 0, sigma: 0.1}}
      cg_offset_y_m: {gauss: {mean: 0, sigma: 0.001}}
      cg_offset_z_m: {gauss: {mean: 0, sigma: 0.001}}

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
  target:                   # the orbit: 300 km circular (above the equatorial radius)
    circular_altitude_m: 300000
    inclination_deg: 28.5   # about the site's latitude: close to due east (the launch azimuth
                            # is the mission step's, over the rotating Earth)
  kick:                     # the transfer the kick circularises at its apogee (docs/orbit.md)
    insertion_altitude_m: 120000
    reserve_mps: 30
  stages:                   # stages 2 and 3 with the kick above them: tau = m0 / flow
    - {exhaust_velocity_mps: 2795.0, characteristic_time_s: 82.95, burnout_epoch_s: 52.59,
       burn_time_s: 51.585526460018436}  # the nominal curve's: guidance is not told the drawn burn
    - {exhaust_velocity_mps: 2785.0, characteristic_time_s: 116.57, burnout_epoch_s: 127.21,
       burn_time_s: 74.62589638631829}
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

navigation:                 # mins 1, mgps 1, mstar 1: the deck's sensor errors
  ins:
    mode: errors
    gyro:                   # emisg, escalg, ebiasg (1 sigma per axis)
      misalignment_rad: [1.1e-4, 1.1e-4, 1.1e-4]
      scale_factor: [2.0e-5, 2.0e-5, 2.0e-5]
      bias_radps: [1.0e-6, 1.0e-6, 1.0e-6]
    accel:                  # emisa, escala, ebiasa
      misalignment_rad: [1.1e-4, 1.1e-4, 1.1e-4]
      scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
      bias_mps2: [3.56e-3, 3.56e-3, 3.56e-3]
    initial_sigma:          # square roots of the original's initial error covariance diagonal
      position_m: [4.550, 4.549, 10.683]
      velocity_mps: [0.0437, 0.0415, 0.0548]
      tilt_rad: [2.33e-4, 2.30e-4, 3.59e-4]
  gps:
    enabled: true
    almanac_time_s: 80000         # almanac_time
    clear_altitude_m: 2317000     # del_rearth
    acquisition_time_s: 10        # gps_acqtime
    update_period_s: 1            # gps_step
    clock_bias_sigma_m: 3         # ucbias_error GAUSS 0 3
    clock_freq_sigma_mps: 0.1     # ucfreq_noise MARKOV 0.1 100
    clock_freq_tau_s: 0.01
    pseudorange_bias_sigma_m: 0.842   # prk_bias GAUSS 0 0.842
    pseudorange_noise_sigma_m: 0.25   # prk_noise MARKOV 0.25 0.002
    pseudorange_noise_tau_s: 500
    range_rate_noise_sigma_mps: 0.03  # drk_noise MARKOV 0.03 100
    range_rate_noise_tau_s: 0.01
    filter:                 # ppos, pvel, pclockb, pclockf; qpos ...; rpos, rvel; uctime_cor
      p_position_m: 5
      p_velocity_mps: 0.2
      p_clock_bias_m: 3
      p_clock_freq_mps: 1
      q_position_m: 0.1
      q_velocity_mps: 0         # the deck's 0.01 stood for the IMU budget, now below
      q_clock_bias_m: 0.5
      q_clock_freq_mps: 0.1
      r_pseudorange_m: 0        # the budget's multipath is the white part (the deck's 1)
      r_range_rate_mps: 0.03    # the receiver's range-rate noise above (the deck's 0.1)
      clock_corr_time_s: 100
      # rocket6's filter (docs/navigation.md): the IMU's error budget as process noise, the
      # accelerometers' thrust-axis scale error, the four channels' errors and the tilt as
      # states (16 in all), started from the INS's own errors.
      q_velocity_from_imu: true
      p_from_ins: true          # P0 of position and velocity: the INS's initial sigmas above
      accel_scale_state: true
      channel_error_states: true
      tilt_states: true
    # The ranging errors of a single-frequency SPS receiver beside the deck's (docs/navigation.md,
    # "The GPS error budget"): signal in space 7.8 m 95 % a satellite (SPS PS 2008), the
    # Klobuchar model's residual (half its delay), DO-229's troposphere and multipath, the four
    # satellites kept until one sets, lock lost to the jerk of an 18 Hz loop (about 20 g/s).
    error_budget:
      enabled: true
  star_tracker:
    enabled: true
    min_altitude_m: 30000         # startrack_alt
    acquisition_time_s: 20        # star_acqtime
    update_period_s: 10           # star_step
    min_elevation_deg: 1          # star_el_min
    bias_sigma_rad: 1.0e-4        # azk_bias, elk_bias GAUSS 0 1e-4
    noise_sigma_rad: 5.0e-5       # azk_noise, elk_noise MARKOV 5e-5 50
    noise_tau_s: 0.02
    # rocket6's limit (docs/scenarios.md): no fix while the body turns faster than 2 deg/s,
    # an engineering estimate of a tracker's tracking rate. At the fixes the vehicle turns at
    # about 0.2 deg/s; the limit binds at staging (6-7 deg/s).
    max_rate_degps: 2

sequence:
  - name: stage1_burnout    # the RCS holds the attitude through the coast (deviation 34)
    when: {burnout: true}
    set: {control: rcs_attitude, hold_attitude: true}
  - name: stage1_jettison   # the spent stage is dropped 0.1 s after its thrust has tailed off
    when: {after_previous_s: {gauss: {mean: 0.1, sigma: 0.01}}}
    set: {separate_stage: 1}
  - name: stage2_ignition   # LTG steers, the nozzle turns the vehicle. A short coast, 0.2 s in
    when: {after_previous_s: {gauss: {mean: 0.1, sigma: 0.01}}}   # all: the unstable stack at 50-100 kPa diverges faster
                                    # than a 2 kN m RCS holds it (docs/scenarios.md)
    set: {ignite_stage: 2, control: rcs_thrust_direction, hold_attitude: true,
          start_guidance: true, rcs_dead_zone_deg: 0.05, rcs_hysteresis_deg: 0.02}
  - name: stage2_burnout    # the thrust has tailed off
    when: {burnout: true}
    set: {}
  - name: stage2_jettison
    when: {after_previous_s: {gauss: {mean: 0.5, sigma: 0.05}}}
    set: {separate_stage: 2}
  - name: stage3_ignition   # 1 s after stage 2's burn-out, as the paper's 51.5 s timer left it
    when: {after_previous_s: {gauss: {mean: 0.5, sigma: 0.05}}}
    set: {ignite_stage: 3}
  - name: transfer_insertion   # guidance cuts stage 3 off on the transfer orbit; the RCS
    when: {beco: true}          # turns to the local horizontal for the coast
    set: {control: rcs_horizontal, hold_attitude: true}
  - name: stage3_jettison
    when: {after_previous_s: {gauss: {mean: 1.0, sigma: 0.1}}}
    set: {separate_stage: 3}
  - name: kick_ignition        # half the designed burn before apogee; the kick's LTG steers
    when: {kick_ignition: true}   # to the circular orbit and cuts the engine off
    set: {ignite_stage: 4, start_kick_guidance: true, control: rcs_thrust_direction}
  - name: orbit_insertion
    when: {beco: true}
    set: {end_run: true}

# Keys drawn together (docs/scenarios.md, "Dispersions"): each stage's gross mass with its
# propellant load, the inert mass independent of both.
dispersion:
  correlations:
    - keys: ['vehicle.stages[0].gross_mass_kg', 'vehicle.stages[0].fuel_mass_kg']
      coefficient: 0.780
    - keys: ['vehicle.stages[1].gross_mass_kg', 'vehicle.stages[1].fuel_mass_kg']
      coefficient: 0.691
    - keys: ['vehicle.stages[2].gross_mass_kg', 'vehicle.stages[2].fuel_mass_kg']
      coefficient: 0.550
    - keys: ['vehicle.stages[3].gross_mass_kg', 'vehicle.stages[3].fuel_mass_kg']
      coefficient: 0.243
