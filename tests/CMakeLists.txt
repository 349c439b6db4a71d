find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(rocket6_unit_tests
  unit/test_sim_time.cpp
  unit/test_table1d.cpp
  unit/test_frames.cpp
  unit/test_gravity.cpp
  unit/test_dynamics.cpp
  unit/test_scenario.cpp
  unit/test_key_schema.cpp
  unit/test_slv.cpp
  unit/test_smoke.cpp
  unit/test_insertion.cpp
  unit/test_ltg.cpp
  unit/test_ltg_coast.cpp
  unit/test_navigation.cpp
  unit/test_gps_errors.cpp
  unit/test_payload_search.cpp
  unit/test_kick.cpp
  unit/test_termination.cpp
  unit/test_actuators.cpp
  unit/test_staging.cpp
  env/test_atmosphere_us76.cpp
  unit/test_random.cpp
  unit/test_weather_atmosphere.cpp
  unit/test_turbulence.cpp
  unit/test_actuator.cpp
  unit/test_rcs.cpp
  unit/test_attitude_control.cpp
  unit/test_sequencer.cpp
  unit/test_tables.cpp
  unit/test_number_text.cpp
  unit/test_dispersion.cpp
  unit/test_mc_statistics.cpp
  unit/test_mc_distributed.cpp
  unit/test_cadac_deck.cpp
  unit/test_shortcuts.cpp
  unit/test_runner.cpp
  unit/test_envelope_goal.cpp
  unit/test_compatibility.cpp
  unit/test_envelope.cpp
  unit/test_daveml.cpp
  unit/test_mission.cpp
  unit/test_ascent_design.cpp
  unit/test_front_end.cpp
  unit/test_mission_step.cpp
  unit/test_sweep_promise.cpp
  unit/test_output_promise.cpp
  unit/test_campaign_promise.cpp
)
target_link_libraries(rocket6_unit_tests PRIVATE rocket6_sweep GTest::gtest_main)
target_compile_definitions(rocket6_unit_tests PRIVATE
  ROCKET6_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ROCKET6_SHARED_DIR="${ROCKET6_SHARED_DIR}")
# Under the sanitizers every test sees ROCKET6_SANITIZED=1: flights that only look for memory
# and undefined-behaviour errors fly at the fast setting there (tests/unit/sanitized.hpp).
if(ROCKET6_SANITIZE)
  gtest_discover_tests(rocket6_unit_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit ENVIRONMENT ROCKET6_SANITIZED=1)
else()
  gtest_discover_tests(rocket6_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

add_subdirectory(nesc)
# The NESC check cases, their quantities and tolerances, each with why: scenarios/nesc/checks.json
# (tools/compare_nesc.py reads the same table).
rocket6_add_nesc_checks(${CMAKE_SOURCE_DIR}/scenarios/nesc/checks.json)

# The bad-input catalogue (tests/bad_inputs/README.md). Sanitizer builds reserve terabytes of
# shadow memory: no virtual memory limit there.
if(ROCKET6_SANITIZE)
  set(bad_inputs_vmem_kb 0)
else()
  set(bad_inputs_vmem_kb 1000000)
endif()
# Four tests of every fourth case each, so that the catalogue (about 140 s of one core in a
# Release build) shares the cores with the rest of the suite instead of being its tail.
foreach(k RANGE 1 4)
  add_test(NAME bad_inputs_${k}of4
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_bad_inputs.sh
                   $<TARGET_FILE:rocket6> ${CMAKE_SOURCE_DIR} ${bad_inputs_vmem_kb})
  set_tests_properties(bad_inputs_${k}of4 PROPERTIES LABELS "bad_inputs;e2e" COST 40
                       ENVIRONMENT "ROCKET6_BAD_INPUTS_SHARD=${k}/4")
endforeach()

add_test(NAME cli_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

add_test(NAME cli_reproducible
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/reproducible.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

add_test(NAME mc_campaign_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc/mc_campaign_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_campaign_end_to_end PROPERTIES TIMEOUT 300)
if(ROCKET6_SANITIZE)
  # Under the sanitizers a run costs ten times as much: fewer, coarser runs, the same checks.
  set_tests_properties(mc_campaign_end_to_end PROPERTIES ENVIRONMENT
    "MC_TEST_RUNS=4;MC_TEST_EXTRA=--set simulation.step_s=0.005 --set control.period_s=0.005 --set simulation.integrator=heun")
endif()

# Orbit-plane targeting in 100 full-error runs (issue 20); fewer under the sanitizers.
add_test(NAME mc_plane_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc/plane_campaign_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_plane_campaign PROPERTIES TIMEOUT 300)
if(ROCKET6_SANITIZE)
  set_tests_properties(mc_plane_campaign PROPERTIES ENVIRONMENT "PLANE_TEST_RUNS=4")
endif()

# The orbital mission in 100 full-error runs (issue 32, docs/orbit.md); fewer under the sanitizers.
add_test(NAME mc_orbit_campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc/orbit_campaign_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(mc_orbit_campaign PROPERTIES TIMEOUT 300)
if(ROCKET6_SANITIZE)
  set_tests_properties(mc_orbit_campaign PROPERTIES ENVIRONMENT "ORBIT_TEST_RUNS=4")
endif()

# Campaigns on MPI ranks and in shards (issue 17), when rocket6-mpi is built.
if(ROCKET6_MPI_BUILT)
  add_test(NAME mc_mpi_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc/mpi_campaign_test.sh $<TARGET_FILE:rocket6>
                   $<TARGET_FILE:rocket6-mpi> ${CMAKE_SOURCE_DIR})
  set_tests_properties(mc_mpi_end_to_end PROPERTIES TIMEOUT 300)
  # Sweeps and capability maps in shards and on MPI ranks (issue 32).
  add_test(NAME sweep_cluster
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_cluster_test.sh
                   $<TARGET_FILE:rocket6> $<TARGET_FILE:rocket6-mpi> ${CMAKE_SOURCE_DIR})
  set_tests_properties(sweep_cluster PROPERTIES TIMEOUT 300)
endif()

# No heap allocation after start-up (issue 8). Its own executable: it replaces the C
# allocator's entry points with counting ones. Exported symbols (-rdynamic) so that the
# allocating call stacks it prints carry function names. Not under the sanitizers, which
# replace the allocator themselves.
if(NOT ROCKET6_SANITIZE AND NOT ROCKET6_FUZZ)
  add_executable(rocket6_no_alloc_tests unit/test_no_alloc.cpp)
  target_link_libraries(rocket6_no_alloc_tests PRIVATE rocket6_cadac rocket6_output GTest::gtest_main)
  target_compile_definitions(rocket6_no_alloc_tests PRIVATE ROCKET6_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(rocket6_no_alloc_tests PROPERTIES ENABLE_EXPORTS ON)
  gtest_discover_tests(rocket6_no_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

add_test(NAME cli_outcomes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/outcomes.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

# Never destroy a user's data (issue 16): outputs, inputs, signals, campaign locks and resumes.
add_test(NAME cli_safety
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/safety.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_safety PROPERTIES TIMEOUT 300
                     ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")

# Every front end keeps the promise (issue 28): sweep, plot, export, replay, mc-merge, the
# translators and the Python module, each area its own script (tests/cli/promise_*.sh).
foreach(area sweep campaign outputs keys)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/promise_${area}.sh)
    add_test(NAME cli_promise_${area}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/promise_${area}.sh
                     $<TARGET_FILE:rocket6> ${CMAKE_SOURCE_DIR})
    set_tests_properties(cli_promise_${area} PROPERTIES TIMEOUT 600 LABELS e2e
                         ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")
  endif()
endforeach()

# The command line's conveniences (issue 33): unknown commands, mc --resume DIR, export DIR,
# plot --out over its own figure, --set of a target's other form and of a mean-less dispersion.
add_test(NAME cli_conveniences
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/conveniences.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

# rocket6 keys (issue 33): the list, a prefix, --json, an unknown prefix.
add_test(NAME cli_keys
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/keys.sh $<TARGET_FILE:rocket6> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_keys PROPERTIES TIMEOUT 120 LABELS e2e)
# One event per happening (issue 33): the ideal insertion's and a converted deck's events, a
# separation per dropped stage, the same in the console, summary.json, the exports and figures.
add_test(NAME cli_events
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/events.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_events PROPERTIES ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")

# bench/side_by_side.py, the timing beside the original ROCKET6G (issue 34), with a stand-in
# for the original: its cases, goal checks and ratios (not the machine's figures). Its runs
# design the ascent as the user's do: not under the sanitizers.
if(NOT ROCKET6_SANITIZE)
  add_test(NAME bench_side_by_side
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/side_by_side.sh $<TARGET_FILE:rocket6>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(bench_side_by_side PROPERTIES
                       ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")
endif()

# Every output column and field documented in docs/outputs.md, and nothing documented that is
# not written (issue 21).
add_test(NAME outputs_documented
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs/outputs_doc.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

# make build is quiet but shows warnings and errors in full (scripts/quiet-build.sh), on a
# tiny CMake project of its own.
add_test(NAME quiet_build
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/quiet_build.sh ${CMAKE_SOURCE_DIR})

add_test(NAME cli_run_failure
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_failure.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

# runs.csv and sweep.csv through one appender: a row that cannot be written is exit 2 with
# its cause, for both.
add_test(NAME cli_row_write_error
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/row_write_error.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})

# The effective scenario is the flown scenario (issue 27): every shipped scenario and deck
# reloaded from its scenario_effective.yaml elsewhere flies the same bytes; a copied scenario
# finds its data along the data path. One of each kind under the sanitizers.
add_test(NAME cli_effective_roundtrip
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/effective_roundtrip.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_effective_roundtrip PROPERTIES TIMEOUT 300
                     ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")

# A CADAC deck flown as the original (the compatibility profile): against the original's own
# time history of the ideal deck (../shared/reference/rocket6g/original_ideal_plot1.csv).
add_test(NAME cadac_profile
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cadac/profile.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cadac_profile PROPERTIES ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")

# tools/compare_cadac.py reads a plot1.asc whose title holds a comma as a plot file (a deck's
# TITLE may), a CSV as a CSV.
add_test(NAME cadac_compare_reader
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cadac/read_original_test.py
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(cadac_compare_reader PROPERTIES LABELS "cadac;python")

# Behaviour identity against stored digests (tests/identity/check_identity.sh). Floating-point
# results are those of the Release build's compiler and flags: not in the sanitizer build.
if(NOT ROCKET6_SANITIZE AND NOT ROCKET6_FUZZ)
  add_test(NAME behaviour_identity
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/identity/check_identity.sh
                   $<TARGET_FILE:rocket6> ${CMAKE_SOURCE_DIR})
  set_tests_properties(behaviour_identity PROPERTIES TIMEOUT 300
                       ENVIRONMENT "ROCKET6_SHARED_DIR=${ROCKET6_SHARED_DIR}")
endif()

# src/ keeps no mutable static state and no folder holds more than a third of it.
add_test(NAME lint_src COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/run_lint.sh ${CMAKE_SOURCE_DIR})

# What users see (issue 21): figures, plot --columns, KML and CZML exports, run progress; and
# replay of a campaign's run, the resume command of an interrupted campaign, redrawn plots.
add_test(NAME visualise
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/visualise/visualise_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
add_test(NAME mc_replay_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mc/replay_resume_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(visualise mc_replay_resume PROPERTIES TIMEOUT 600)


# Labels: `unit` (GoogleTest cases), `lint`, `e2e` (the command line end to end) beside
# `nesc`, `python`, `examples` and `bad_inputs`; `make test-quick` is `ctest -L 'unit|lint'`.
# COST: the long tests start first. ctest -j starts the highest cost first; without it, on a
# fresh build tree (no Testing/Temporary/CTestCostData.txt yet), the end-to-end tests would
# start after the 300 unit tests and the longest of them would run alone at the end. Seconds
# of one core in a Release build (2026-12-23); the order is what matters.
set(rocket6_test_costs
  behaviour_identity 90 cli_outcomes 85 mc_mpi_end_to_end 80 visualise 55 mc_replay_resume 40
  mc_campaign_end_to_end 37 cli_safety 25 mc_plane_campaign 22 mc_orbit_campaign 15 cadac_profile 18
  cli_effective_roundtrip 30 cli_end_to_end 12 outputs_documented 10 cli_reproducible 5 cli_run_failure 3 quiet_build 3
  cli_promise_campaign 60 cli_promise_sweep 35 cli_promise_outputs 15 cli_promise_keys 1
  cli_conveniences 10 sweep_cluster 30 cli_events 8 cli_keys 3 nesc_compare_tool 5
  bench_side_by_side 6)
while(rocket6_test_costs)
  list(POP_FRONT rocket6_test_costs name cost)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${cost})
    set_property(TEST ${name} APPEND PROPERTY LABELS e2e)
  endif()
endwhile()
set_property(TEST lint_src APPEND PROPERTY LABELS lint)
if(ROCKET6_SANITIZE)
  get_property(rocket6_tests DIRECTORY PROPERTY TESTS)
  foreach(name IN LISTS rocket6_tests)
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT ROCKET6_SANITIZED=1)
  endforeach()
endif()
