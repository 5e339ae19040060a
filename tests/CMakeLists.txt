find_package(GTest REQUIRED)
include(GoogleTest)

# Three tiers (STYLE.md): unit (milliseconds), physics (seconds, every build), and
# validation (minutes, opt-in: ctest -L validation).
function(sedonset_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sedonset_cli GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${SEDONSET_WARNINGS})
  # Four test files per compiled unit: gtest, nlohmann-json and the helpers are parsed
  # once per unit, not once per file (the ASan build is CI's longest step). Names at file
  # scope must therefore differ between test files, anonymous namespaces included.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  # testkit::temp_dir: per build, so that two builds' tests can run at once.
  target_compile_definitions(${name} PRIVATE SEDONSET_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

sedonset_test(test_unit unit
  core/test_contact_law.cpp core/test_grains.cpp core/test_one_grain_forces.cpp core/test_neighbor_list.cpp core/test_asperity.cpp core/test_rng.cpp core/test_contact_history.cpp core/test_kernel_choice.cpp core/test_near_rows.cpp
  fluid/test_geometry.cpp core/test_packing.cpp core/test_packing_moved.cpp fluid/test_fluid_params.cpp fluid/test_wall_law.cpp core/test_turbulence.cpp
  protocol/test_lattice.cpp protocol/test_observables.cpp
  io/test_config.cpp io/test_files.cpp
  analysis/test_shields_fits.cpp analysis/test_threshold_search.cpp analysis/test_power_fits.cpp analysis/test_weibull.cpp analysis/test_arrest_hazard.cpp analysis/test_hazard_search.cpp analysis/test_lift_fit.cpp analysis/test_bed_profiles.cpp
  protocol/test_onset.cpp protocol/test_hops.cpp protocol/test_stop_window.cpp study/test_study_setup.cpp study/test_threshold_hazard.cpp study/test_search_replay.cpp)
sedonset_test(test_physics physics
  physics/test_collisions.cpp physics/test_friction.cpp physics/test_gear6.cpp physics/test_asperity_dynamics.cpp physics/test_drag.cpp physics/test_invariants.cpp physics/test_beds.cpp physics/test_reference.cpp physics/test_checkpoint.cpp physics/test_run_resume.cpp physics/test_phi_skip.cpp physics/test_contact_kernel.cpp physics/test_wall_flow.cpp physics/test_turbulence_run.cpp physics/test_wet_restitution.cpp physics/test_stop_verdict.cpp
  io/test_cli.cpp study/test_study.cpp study/test_onset_study.cpp study/test_comparison_studies.cpp)
target_compile_definitions(test_physics PRIVATE SEDONSET_PYTHON="${SEDONSET_PYTHON}"
                           SEDONSET_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SEDONSET_BINARY="$<TARGET_FILE:sedonset>")
add_dependencies(test_physics sedonset)
# The stored reference hashes (physics/test_reference.cpp) hold for portable builds only.
if(SEDONSET_NATIVE)
  target_compile_definitions(test_physics PRIVATE SEDONSET_NATIVE_BUILD)
endif()
target_compile_definitions(test_unit PRIVATE SEDONSET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sedonset_test(test_validation validation physics/test_validation.cpp)
target_compile_definitions(test_validation PRIVATE SEDONSET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# docs/ARCHITECTURE.md's layers, on the include lines of src/.
add_test(NAME Layering.IncludesFollowTheArchitecture
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.sh ${PROJECT_SOURCE_DIR}/src)
set_tests_properties(Layering.IncludesFollowTheArchitecture PROPERTIES LABELS unit)
# Every key the code names as a string is a key of the schema.
add_test(NAME Layering.KeyNamesInTheCodeAreSchemaKeys
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_keys.sh ${PROJECT_SOURCE_DIR}/src
                 ${PROJECT_SOURCE_DIR}/apps $<TARGET_FILE:sedonset>)
set_tests_properties(Layering.KeyNamesInTheCodeAreSchemaKeys PROPERTIES LABELS unit)

# The Python module (python/sedonset_module.cpp), by pytest with the interpreter it was
# built for.
if(TARGET sedonset_python)
  add_test(NAME Python.Module COMMAND ${SEDONSET_PYTHON} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES LABELS physics ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SEDONSET_BINARY=$<TARGET_FILE:sedonset>")
  # `pip install .` (README "Python") into a fresh virtual environment.
  add_test(NAME Python.PipInstall COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/test_pip_install.sh ${PROJECT_SOURCE_DIR}
                                          ${PROJECT_BINARY_DIR} ${SEDONSET_MODULE_PYTHON})
  set_tests_properties(Python.PipInstall PROPERTIES LABELS physics RUN_SERIAL ON)
endif()

# bench/validation/validation_caps.py (VALIDATION.md §a: Θc at shorter caps from a long study's
# runs) on a synthetic study derived by hand; the standard library only.
if(SEDONSET_PYTHON)
  add_test(NAME Bench.ValidationCapsRederivesShorterCaps
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_validation_caps.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.ValidationCapsRederivesShorterCaps PROPERTIES LABELS unit)
  # bench/validation/arrest_rates.py (VALIDATION.md §a: λ(Θ) fitted across studies of one bed).
  add_test(NAME Bench.ArrestRatesFitAndMergeStudies
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_arrest_rates.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.ArrestRatesFitAndMergeStudies PROPERTIES LABELS unit)
  # bench/validation/schedule_replay.py (PERFORMANCE.md: how many cores one threshold search keeps busy).
  add_test(NAME Bench.ScheduleReplayOfASearch
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_schedule_replay.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.ScheduleReplayOfASearch PROPERTIES LABELS unit)
  # bench/validation/paper_cost.py (docs/USAGE.md: what a paper-size map costs).
  add_test(NAME Bench.PaperCostOfAMap
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_paper_cost.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.PaperCostOfAMap PROPERTIES LABELS unit)
  # bench/validation/validation_claims.py (VALIDATION.md §b: claims at ten members, two seed sets).
  add_test(NAME Bench.ValidationClaimsVerdicts
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_validation_claims.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.ValidationClaimsVerdicts PROPERTIES LABELS unit)
  # bench/validation/extensions_plot.py (docs/EXTENSIONS.md: the curves beyond the study).
  add_test(NAME Bench.ExtensionsPlotSummary
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_extensions_plot.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.ExtensionsPlotSummary PROPERTIES LABELS unit)
  # bench/validation/flux_bursts.py (docs/EXTENSIONS.md: intermittency of transport).
  add_test(NAME Bench.FluxBurstsCounted
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_flux_bursts.py
                   ${PROJECT_SOURCE_DIR}/bench/validation)
  set_tests_properties(Bench.FluxBurstsCounted PROPERTIES LABELS unit)
  # python/sedonset_plots/hazard.py (Θc at observation times, the per-level rates).
  add_test(NAME Plots.HazardRatesAndFigure
           COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plots/test_hazard_plot.py ${PROJECT_SOURCE_DIR}/python)
  set_tests_properties(Plots.HazardRatesAndFigure PROPERTIES LABELS unit)
  # The docs: every path they cite exists, and PERFORMANCE.md's tables are their records'.
  add_test(NAME Docs.EveryCitedPathExists COMMAND ${SEDONSET_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_doc_paths.py
                                                  ${PROJECT_SOURCE_DIR})
  add_test(NAME Docs.PerformanceTablesMatchTheirRecords
           COMMAND ${SEDONSET_PYTHON} ${PROJECT_SOURCE_DIR}/bench/perf/render_performance.py --check)
  set_tests_properties(Docs.EveryCitedPathExists Docs.PerformanceTablesMatchTheirRecords PROPERTIES LABELS unit)
endif()

# SIGTERM mid-run, then --resume: the files of the run that never stopped.
add_test(NAME Checkpoint.SigtermThenResumeGivesIdenticalFiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/io/sigterm_resume.sh $<TARGET_FILE:sedonset>
                 ${CMAKE_CURRENT_BINARY_DIR}/sigterm_resume)
set_tests_properties(Checkpoint.SigtermThenResumeGivesIdenticalFiles PROPERTIES LABELS physics)

# A small threshold study under `mpirun -np 2` must equal the local one.
if(SEDONSET_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME Study.MpiEqualsLocal
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_equals_local.sh $<TARGET_FILE:sedonset>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi_study)
  # Open MPI's own allocations at exit are not ours to fix: no leak report under ASan.
  set_tests_properties(Study.MpiEqualsLocal PROPERTIES LABELS physics ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
