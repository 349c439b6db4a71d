# Verification against NASA's NESC 6-DoF atmospheric check cases (NASA/TM-2015-218675).
# nesc_check runs rocket6 on a case and compares the trajectory with the envelope of the
# reference sims in ${ROCKET6_SHARED_DIR}/reference/nesc; it exits 77 (skipped) when the
# reference data is not there. The top-level CMakeLists defines ROCKET6_SHARED_DIR and the
# rocket6 target and calls rocket6_add_nesc_test() once per case.

if(NOT TARGET fmt::fmt)
  find_package(fmt REQUIRED)
endif()

add_executable(nesc_check nesc_check.cpp)
target_compile_features(nesc_check PRIVATE cxx_std_20)
target_link_libraries(nesc_check PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# rocket6_add_nesc_test(NAME CASE_DIR_NAME SCENARIO QUANTITIES [TOLERANCES name=abs:rel,...]
#                       [THRUST_EVENTS name,...] [UNTIL seconds])
#   NAME           ctest name; the run goes to ${CMAKE_CURRENT_BINARY_DIR}/NAME
#   CASE_DIR_NAME  directory under reference/nesc/cases, e.g. Atmos_01_DroppedSphere
#   SCENARIO       scenario file; a relative path is taken from the calling CMakeLists' directory
#   QUANTITIES     quantities to compare, comma- or semicolon-separated ("" = nesc_check's default)
#   TOLERANCES     optional envelope widening overrides, passed to --tolerances
#   THRUST_EVENTS  optional: our events matched, in order, with the reference's thrust jumps
#   UNTIL          optional: compare the samples up to this time (s) only
function(rocket6_add_nesc_test NAME CASE_DIR_NAME SCENARIO QUANTITIES)
  cmake_parse_arguments(PARSE_ARGV 4 arg "" "TOLERANCES;THRUST_EVENTS;UNTIL" "")
  if(NOT DEFINED ROCKET6_SHARED_DIR)
    message(WARNING "rocket6_add_nesc_test(${NAME}): ROCKET6_SHARED_DIR is not set; "
                    "the test will be skipped")
  endif()
  if(IS_ABSOLUTE "${SCENARIO}")
    set(scenario "${SCENARIO}")
  else()
    set(scenario "${CMAKE_CURRENT_SOURCE_DIR}/${SCENARIO}")
  endif()
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/${NAME}")
  set(args
      --rocket6 "$<TARGET_FILE:rocket6>"
      --scenario "${scenario}"
      --refdir "${ROCKET6_SHARED_DIR}/reference/nesc/cases/${CASE_DIR_NAME}"
      --out "${out_dir}"
      --report "${out_dir}/report.json")
  # An unquoted list given as QUANTITIES spills into the extra arguments: collect it back.
  set(quantities ${QUANTITIES} ${arg_UNPARSED_ARGUMENTS})
  list(JOIN quantities "," quantities)
  if(NOT quantities STREQUAL "")
    list(APPEND args --quantities "${quantities}")
  endif()
  if(DEFINED arg_TOLERANCES AND NOT arg_TOLERANCES STREQUAL "")
    list(APPEND args --tolerances "${arg_TOLERANCES}")
  endif()
  if(DEFINED arg_UNTIL AND NOT arg_UNTIL STREQUAL "")
    list(APPEND args --until "${arg_UNTIL}")
  endif()
  if(DEFINED arg_THRUST_EVENTS AND NOT arg_THRUST_EVENTS STREQUAL "")
    list(APPEND args --thrust-events "${arg_THRUST_EVENTS}")
  endif()
  add_test(NAME ${NAME} COMMAND nesc_check ${args})
  set_tests_properties(${NAME} PROPERTIES SKIP_RETURN_CODE 77 LABELS nesc)
endfunction()
