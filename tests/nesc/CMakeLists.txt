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
#                       [THRUST_EVENTS name,...] [EVENT_TOLERANCE seconds] [UNTIL seconds])
#   NAME           ctest name; the run goes to ${CMAKE_CURRENT_BINARY_DIR}/NAME
#   CASE_DIR_NAME  directory under reference/nesc/cases, e.g. Atmos_01_DroppedSphere
#   SCENARIO       scenario file; a relative path is taken from the calling CMakeLists' directory
#   QUANTITIES     quantities to compare, comma- or semicolon-separated ("" = nesc_check's default)
#   TOLERANCES     envelope widening of every compared quantity, passed to --tolerances
#   THRUST_EVENTS  optional: our events matched, in order, with the reference's thrust jumps
#   EVENT_TOLERANCE optional: allowed difference of those instants, s
#   UNTIL          optional: compare the samples up to this time (s) only
function(rocket6_add_nesc_test NAME CASE_DIR_NAME SCENARIO QUANTITIES)
  cmake_parse_arguments(PARSE_ARGV 4 arg "" "TOLERANCES;THRUST_EVENTS;EVENT_TOLERANCE;UNTIL" "")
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
  if(DEFINED arg_EVENT_TOLERANCE AND NOT arg_EVENT_TOLERANCE STREQUAL "")
    list(APPEND args --event-tolerance "${arg_EVENT_TOLERANCE}")
  endif()
  add_test(NAME ${NAME} COMMAND nesc_check ${args})
  set_tests_properties(${NAME} PROPERTIES SKIP_RETURN_CODE 77 LABELS nesc)
endfunction()

# rocket6_add_nesc_checks(CHECKS_JSON): one rocket6_add_nesc_test per entry of the checks table
# (scenarios/nesc/checks.json, which tools/compare_nesc.py reads too: one place for the
# scenarios, quantities and tolerances). Every compared quantity gets its tolerance from the
# check's "tolerances", else from "default_tolerances".
function(rocket6_add_nesc_checks CHECKS_JSON)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CHECKS_JSON}")
  file(READ "${CHECKS_JSON}" json)
  get_filename_component(scenario_dir "${CHECKS_JSON}" DIRECTORY)
  string(JSON count LENGTH "${json}" checks)
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    string(JSON check GET "${json}" checks ${i})
    string(JSON name GET "${check}" name)
    string(JSON case_dir GET "${check}" case)
    string(JSON scenario GET "${check}" scenario)
    string(JSON n_quantities LENGTH "${check}" quantities)
    math(EXPR last_q "${n_quantities} - 1")
    set(quantities "")
    set(tolerances "")
    foreach(k RANGE ${last_q})
      string(JSON quantity GET "${check}" quantities ${k})
      list(APPEND quantities "${quantity}")
      string(JSON tolerance ERROR_VARIABLE no_override GET "${check}" tolerances ${quantity})
      if(no_override)
        string(JSON tolerance ERROR_VARIABLE no_default GET "${json}" default_tolerances
               ${quantity})
        if(no_default)
          message(FATAL_ERROR "${CHECKS_JSON}: check ${name}: no tolerance for ${quantity} "
                              "(neither in its \"tolerances\" nor in \"default_tolerances\")")
        endif()
      endif()
      string(JSON abs GET "${tolerance}" abs)
      string(JSON rel GET "${tolerance}" rel)
      list(APPEND tolerances "${quantity}=${abs}:${rel}")
    endforeach()
    list(JOIN quantities "," quantities)
    list(JOIN tolerances "," tolerances)
    set(extra "")
    string(JSON until ERROR_VARIABLE no_until GET "${check}" until_s)
    if(NOT no_until)
      list(APPEND extra UNTIL "${until}")
    endif()
    string(JSON n_events ERROR_VARIABLE no_events LENGTH "${check}" thrust_events)
    if(NOT no_events AND n_events GREATER 0)
      math(EXPR last_e "${n_events} - 1")
      set(events "")
      foreach(k RANGE ${last_e})
        string(JSON event GET "${check}" thrust_events ${k})
        list(APPEND events "${event}")
      endforeach()
      list(JOIN events "," events)
      list(APPEND extra THRUST_EVENTS "${events}")
    endif()
    string(JSON event_tolerance ERROR_VARIABLE no_event_tolerance GET "${check}"
           event_tolerance_s)
    if(NOT no_event_tolerance)
      list(APPEND extra EVENT_TOLERANCE "${event_tolerance}")
    endif()
    rocket6_add_nesc_test(${name} ${case_dir} "${scenario_dir}/${scenario}" "${quantities}"
                          TOLERANCES "${tolerances}" ${extra})
  endforeach()
endfunction()

# tools/compare_nesc.py, the NESC comparison a user runs (docs/validation.md), on case 1.
add_test(NAME nesc_compare_tool
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_tool_test.sh $<TARGET_FILE:rocket6>
                 ${CMAKE_SOURCE_DIR} ${ROCKET6_SHARED_DIR})
set_tests_properties(nesc_compare_tool PROPERTIES SKIP_RETURN_CODE 77 LABELS "nesc;python")
