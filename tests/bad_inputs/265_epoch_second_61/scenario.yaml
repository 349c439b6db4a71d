# Bad-input case: the NESC dropped sphere (check case 6) with a bad launch epoch; see what.
# Values converted from the case's US customary units to SI.
name: atmos_06_sphere_drag
description: "US76 atmosphere and constant drag CD = 0.1."
earth:            # WGS84 ellipsoid, J2 gravitation, rotating (CASES.md constants = defaults)
  shape: ellipsoid
  gravity: j2
  rotating: true
atmosphere:
  model: us76
simulation:
  step_s: 0.001
  record_period_s: 0.1
  end_time_s: 30.0
initial:
  lat_deg: 0.0
  lon_deg: 0.0
  alt_m: 9144.0
  velocity_ned_mps: [0.0, 0.0, 0.0]
  body_rates_degps: [0.0, 0.0, 0.0]
  body_rates_frame: inertial
  epoch_utc: "2026-06-30T23:59:61Z"
vehicle:
  mass_kg: 14.59390294
  inertia_kgm2: {ixx: 4.880944614, iyy: 4.880944614, izz: 4.880944614}
  aero:
    ref_area_m2: 0.01824146545   # 0.1963495 ft^2 (6 in diameter)
    cd: 0.1
