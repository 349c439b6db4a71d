# Bad-input case: a one-stage SLV on the shipped aero deck; see what for the mistake in it.
name: bad_input_slv
simulation:
  step_s: 0.001
  end_time_s: 1.0
initial:
  lat_deg: 34.68
  lon_deg: -120.49
  alt_m: 100.0
  theta_deg: 90.0
vehicle:
  model: slv
  aero_deck: ../../../data/slv/aero_deck.yaml
  ref_area_m2: 0.811
  ref_length_m: 2.032
  nozzle_station_m: 16.84
  stages:
    - aero_config: slv3
      gross_mass_kg: 48984
      fuel_mass_kg: 31175
      isp_s: 279.2
      fuel_flow_kgps: 514.1
      nozzle_exit_area_m2: 0.5
      xcg_full_m: 10.53
      xcg_empty_m: 6.76
      roll_moi_full_kgm2: 21.94e3
      roll_moi_empty_kgm2: 6.95e3
      trans_moi_full_kgm2: 671.62e3
      trans_moi_empty_kgm2: 158.83e3
      xcg_ref_m: 8.6435
flight:
  ignite_stage: 1
