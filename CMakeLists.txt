cmake_minimum_required(VERSION 3.25)
project(rocket6 VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROCKET6_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROCKET6_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz.sh)" OFF)
option(ROCKET6_BUILD_TESTS "Build the test suite" ON)
option(ROCKET6_BUILD_BENCH "Build the benchmarks" ON)
option(ROCKET6_BUILD_PYTHON "Build the Python module rocket6 (python/, pybind11)" ON)
option(ROCKET6_STATIC "Link the rocket6 executable statically but for the C library and NLopt \
(it starts about 4 ms sooner: no C++ libraries to map and relocate); not with sanitizers or \
fuzzing" ON)
set(ROCKET6_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The shared reference material (NESC check cases, original decks)")

add_compile_options(-Wall -Wextra -Wpedantic)
# The Python module is a shared object holding the libraries: position-independent code, and
# no interposition of their own functions (so that the compiler inlines them as before).
if(ROCKET6_SANITIZE OR ROCKET6_FUZZ)
  set(ROCKET6_BUILD_PYTHON OFF)
endif()
if(ROCKET6_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
if(ROCKET6_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ROCKET6_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROCKET6_FUZZ needs clang's libFuzzer: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library; the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# A static rocket6 needs yaml-cpp's static library (Debian's libyaml-cpp-dev has it) and fmt
# compiled into the code (Debian ships fmt shared only: its header-only mode, for this build's
# libraries). The libraries and tests link as usual; only the executable is static.
set(ROCKET6_STATIC_EXE OFF)
if(ROCKET6_STATIC AND NOT ROCKET6_SANITIZE AND NOT ROCKET6_FUZZ)
  find_library(ROCKET6_YAML_CPP_STATIC NAMES libyaml-cpp.a)
  if(ROCKET6_YAML_CPP_STATIC)
    set(ROCKET6_STATIC_EXE ON)
  else()
    message(STATUS "rocket6: no static yaml-cpp library; the executable links dynamically")
  endif()
endif()
if(ROCKET6_STATIC_EXE)
  set(ROCKET6_FMT fmt::fmt-header-only)
else()
  set(ROCKET6_FMT fmt::fmt)
endif()
# yaml-cpp as the linking target wants it: static for a target with ROCKET6_STATIC_LINK set.
add_library(rocket6_yaml_cpp INTERFACE)
target_include_directories(rocket6_yaml_cpp INTERFACE
  $<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>)
if(ROCKET6_STATIC_EXE)
  target_link_libraries(rocket6_yaml_cpp INTERFACE
    "$<IF:$<BOOL:$<TARGET_PROPERTY:ROCKET6_STATIC_LINK>>,${ROCKET6_YAML_CPP_STATIC},yaml-cpp>")
else()
  target_link_libraries(rocket6_yaml_cpp INTERFACE yaml-cpp)
endif()

# Layers, each linking only those below: the order is the table of docs/architecture.md,
# which tests/lint/check_layers.py (ctest lint_src) holds the includes to.
add_library(rocket6_core src/core/error.cpp src/core/table.cpp src/core/random.cpp)
target_include_directories(rocket6_core PUBLIC src)
target_link_libraries(rocket6_core PUBLIC Eigen3::Eigen ${ROCKET6_FMT})

add_library(rocket6_frames src/frames/geodetic.cpp src/frames/rotations.cpp)
target_link_libraries(rocket6_frames PUBLIC rocket6_core)

add_library(rocket6_env src/env/atmosphere_us76.cpp src/env/gravity.cpp src/env/wind.cpp
                       src/env/weather_atmosphere.cpp src/env/turbulence.cpp)
target_link_libraries(rocket6_env PUBLIC rocket6_frames)

add_library(rocket6_vehicle src/vehicle/air_data.cpp src/vehicle/constant_aero.cpp
                           src/vehicle/actuator.cpp src/vehicle/slv.cpp)
target_link_libraries(rocket6_vehicle PUBLIC rocket6_frames)

# DAVE-ML (AIAA S-119) models: the reader (pugixml, Debian's libpugixml-dev) and the evaluator.
find_package(pugixml REQUIRED)
add_library(rocket6_daveml src/daveml/model.cpp src/daveml/reader.cpp src/daveml/units.cpp)
# Its static library: the same in the static rocket6 and in the tests.
target_link_libraries(rocket6_daveml PUBLIC rocket6_core PRIVATE pugixml::static)

add_library(rocket6_dynamics src/dynamics/plant.cpp src/dynamics/rigid_body_model.cpp
                             src/dynamics/slv_model.cpp src/dynamics/daveml_model.cpp)
target_link_libraries(rocket6_dynamics PUBLIC rocket6_env rocket6_vehicle rocket6_daveml)

add_library(rocket6_gnc src/gnc/attitude_control.cpp src/gnc/autopilot.cpp src/gnc/kepler.cpp src/gnc/ltg.cpp src/gnc/orbit_plane.cpp src/gnc/rcs.cpp src/gnc/nozzle_steering.cpp
  src/gnc/ins.cpp src/gnc/gps.cpp src/gnc/gps_errors.cpp src/gnc/star_tracker.cpp)
target_link_libraries(rocket6_gnc PUBLIC rocket6_dynamics)

add_library(rocket6_sim src/sim/scenario.cpp src/sim/sequencer.cpp src/sim/observation.cpp
                        src/sim/envelope.cpp src/sim/feasibility.cpp src/sim/compatibility.cpp
                        src/sim/mission.cpp
                        src/sim/kick.cpp
                        src/sim/ascent_design.cpp
                        src/sim/vehicle_sim.cpp)
target_link_libraries(rocket6_sim PUBLIC rocket6_dynamics rocket6_gnc)
# NLopt (Debian's libnlopt-dev) for the optimised ascent (sim/ascent_design.hpp): its C
# interface, a shared library (Debian ships no static one) that needs only libc and libm.
find_path(ROCKET6_NLOPT_INCLUDE nlopt.h REQUIRED)
find_library(ROCKET6_NLOPT_LIBRARY nlopt REQUIRED)
target_include_directories(rocket6_sim PRIVATE ${ROCKET6_NLOPT_INCLUDE})
target_link_libraries(rocket6_sim PRIVATE ${ROCKET6_NLOPT_LIBRARY})

# Reading and writing files, split by concern: generic strict readers (text, YAML, CSV); the
# native scenario and table formats; the original's CADAC decks translated; run outputs.
find_package(Threads REQUIRED)
add_library(rocket6_config src/config/yaml_reader.cpp src/config/text_file.cpp src/config/csv.cpp
            src/config/row_file.cpp)
target_link_libraries(rocket6_config PUBLIC rocket6_core rocket6_yaml_cpp)

add_library(rocket6_scenario src/scenario/scenario_loader.cpp src/scenario/dispersion.cpp
                             src/scenario/data_files.cpp src/scenario/daveml_vehicle.cpp
                             src/scenario/table_files.cpp src/scenario/key_schema.cpp
                             src/scenario/key_meanings.cpp)
target_link_libraries(rocket6_scenario PUBLIC rocket6_sim rocket6_config Threads::Threads)
# rocket6's own data/, the last directory of the data search path (docs/scenarios.md).
target_compile_definitions(rocket6_scenario PRIVATE ROCKET6_DATA_DIR="${CMAKE_SOURCE_DIR}/data")

add_library(rocket6_cadac src/cadac/cadac_deck.cpp src/cadac/cadac_tables.cpp
                          src/cadac/deck_convert.cpp)
target_link_libraries(rocket6_cadac PUBLIC rocket6_scenario)

add_library(rocket6_output src/output/run_output.cpp src/output/number_text.cpp
                           src/output/output_place.cpp
                           src/output/run_record.cpp
                           src/output/fields.cpp src/output/plot.cpp src/output/export.cpp)
target_link_libraries(rocket6_output PUBLIC rocket6_scenario nlohmann_json::nlohmann_json
                                            Threads::Threads)

# The runner: load a scenario or deck, sample a run, fly it, deliver its results to sinks.
# Every front end calls it.
add_library(rocket6_runner src/runner/runner.cpp src/runner/report.cpp src/runner/commands.cpp
                          src/runner/keys_command.cpp)
target_link_libraries(rocket6_runner PUBLIC rocket6_cadac rocket6_output)

# Monte Carlo campaigns (dispersed runs on a thread pool, run tables, statistics), above io.
add_library(rocket6_mc src/mc/campaign.cpp src/mc/commands.cpp src/mc/run_table.cpp src/mc/statistics.cpp
                      src/mc/progress.cpp src/mc/run_queue.cpp src/mc/shard.cpp
                      src/mc/campaign_statistics.cpp src/mc/sensitivity.cpp
                      src/mc/column_spill.cpp src/mc/replay.cpp)
target_link_libraries(rocket6_mc PUBLIC rocket6_runner Threads::Threads)

# Trade studies: a scenario over a grid of key values (sweep.csv), above the campaigns.
add_library(rocket6_sweep src/sweep/sweep.cpp src/sweep/sweep_merge.cpp
                          src/trade/payload_search.cpp)
target_link_libraries(rocket6_sweep PUBLIC rocket6_mc)
# The sweeps' figures (SweepPlotScript), for every front end that draws them.
target_compile_definitions(rocket6_sweep PRIVATE
  ROCKET6_SWEEP_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/tools/rocket6_sweep_plot.py")

add_executable(rocket6 apps/rocket6_main.cpp)
target_link_libraries(rocket6 PRIVATE rocket6_sweep CLI11::CLI11)
if(ROCKET6_STATIC_EXE)
  set_target_properties(rocket6 PROPERTIES ROCKET6_STATIC_LINK ON)
  # Everything static but the C library and NLopt (shared only in Debian): C++'s runtime,
  # yaml-cpp, fmt and rocket6's own libraries, whose relocations were the start-up's cost.
  # 200 starts of `rocket6 --version` alternated with the fully static program took no longer
  # (4.05-4.23 s against 4.47-5.10 s on a loaded machine, 2026-12-24).
  target_link_options(rocket6 PRIVATE -static-libstdc++ -static-libgcc)
endif()
target_compile_definitions(rocket6 PRIVATE
  ROCKET6_VERSION="${PROJECT_VERSION}"
  ROCKET6_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/tools/rocket6_plot.py"
  ROCKET6_DATA_DIR="${CMAKE_SOURCE_DIR}/data")

# rocket6-mpi: campaigns on MPI ranks (docs/cluster.md), a dynamically linked program of its
# own (rocket6 is static; an MPI library loads its transports as plug-ins). Built when MPI is
# found (Debian's OpenMPI, scripts/setup-deps.sh); not in the sanitizer and fuzzing builds.
set(ROCKET6_MPI_BUILT OFF)
if(NOT ROCKET6_SANITIZE AND NOT ROCKET6_FUZZ)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  set(ROCKET6_MPI_BUILT ON)
  add_library(rocket6_mc_mpi src/mc/mpi_campaign.cpp)
  target_link_libraries(rocket6_mc_mpi PUBLIC rocket6_mc MPI::MPI_CXX)
  target_compile_definitions(rocket6_mc_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  # Sweeps and capability maps on the ranks (rocket6-mpi sweep).
  add_library(rocket6_sweep_mpi src/sweep/mpi_sweep.cpp)
  target_link_libraries(rocket6_sweep_mpi PUBLIC rocket6_sweep rocket6_mc_mpi)
  target_compile_definitions(rocket6_sweep_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  add_executable(rocket6-mpi apps/rocket6_mpi_main.cpp)
  target_link_libraries(rocket6-mpi PRIVATE rocket6_sweep_mpi CLI11::CLI11)
  target_compile_definitions(rocket6-mpi PRIVATE ROCKET6_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
    OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()

if(ROCKET6_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROCKET6_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ROCKET6_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ROCKET6_FUZZ)
  add_subdirectory(fuzz)
endif()
