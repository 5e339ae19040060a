cmake_minimum_required(VERSION 3.25)
project(sedonset VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -ffp-contract=off: no fused multiply-add contraction, so a seed gives the same
# trajectory whatever the compiler decides to fuse (results are bit-reproducible).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -fno-math-errno: sqrt becomes one instruction (no errno branch); results unchanged.
# -fopenmp-simd: the `omp simd` loops over list rows (reductions in a fixed lane order).
add_compile_options(-ffp-contract=off -fno-math-errno -fopenmp-simd)

# Wide vectors (AVX2/AVX-512) for the pair loops. The binary then runs only on CPUs like
# the one that built it; turn off for a portable build (results differ only in the
# summation order of the vectorised row sums).
option(SEDONSET_NATIVE "Compile for the building machine's CPU (-march=native)" ON)
if(SEDONSET_NATIVE)
  add_compile_options(-march=native)
  # One Highway target, the building CPU's: its default set can leave that baseline out
  # (GCC 12 on this machine's AVX-512 flavour), which Highway refuses to compile.
  add_compile_definitions(HWY_COMPILE_ONLY_STATIC=1)
endif()

option(SEDONSET_WERROR "Treat warnings as errors" OFF)
option(SEDONSET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(SEDONSET_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(SEDONSET_WERROR)
  list(APPEND SEDONSET_WARNINGS -Werror)
endif()
if(SEDONSET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 at -O1 with the sanitizers reports std::variant's vector members as "maybe
  # uninitialized" when a KeySpec is built (a known false positive of that combination);
  # the release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND SEDONSET_WARNINGS -Wno-maybe-uninitialized)
  endif()
endif()

# The Python module (python/sedonset_module.cpp) links the static libraries into a shared
# object, so they are compiled position-independent when it is built; sanitizer builds
# skip it (an ASan-instrumented module would need the runtime preloaded into Python).
option(SEDONSET_PYTHON_MODULE "Build the sedonset Python module (pybind11)" ON)
if(SEDONSET_SANITIZE)
  set(SEDONSET_PYTHON_MODULE OFF)
endif()
if(SEDONSET_PYTHON_MODULE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(hwy REQUIRED)  # Highway: portable vector kernels with runtime dispatch

function(sedonset_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE ${SEDONSET_WARNINGS})
endfunction()

# The fluid model as pure math (geometry of overlaps, (Θ, Re*) → coefficients, f(φ)),
# below the engine: core uses it, it uses nothing of core.
sedonset_library(sedonset_fluid src/fluid/fluid_params.cpp src/fluid/wall_law.cpp)
sedonset_library(sedonset_core src/core/neighbor_list.cpp src/core/packing.cpp src/core/probe_simd.cpp src/core/contact_simd_friction.cpp src/core/contact_simd_normal.cpp src/core/fluctuation_simd.cpp src/core/engine.cpp
                 src/core/engine_forces.cpp src/core/engine_asperity.cpp src/core/engine_diagnostics.cpp src/core/engine_turbulence.cpp src/core/engine_state.cpp src/core/asperity.cpp)
target_link_libraries(sedonset_core PUBLIC sedonset_fluid OpenMP::OpenMP_CXX fmt::fmt hwy::hwy)
# The vector probe pass gives the scalar pass's bits because neither fuses multiply-adds:
# -ffp-contract=off holds for every file (add_compile_options above).

sedonset_library(sedonset_protocol src/protocol/lattice.cpp src/protocol/observables.cpp src/protocol/cessation.cpp src/protocol/blowup.cpp
                 src/protocol/onset.cpp src/protocol/hops.cpp)
target_link_libraries(sedonset_protocol PUBLIC sedonset_core)

# Presets are TOML files in presets/, compiled into the binary so `sedonset preset`
# and `sedonset run S-1-quick` work from any directory.
file(GLOB SEDONSET_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/presets/*.toml)
set(SEDONSET_PRESETS_CPP ${PROJECT_BINARY_DIR}/generated/presets.cpp)
add_custom_command(
  OUTPUT ${SEDONSET_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SEDONSET_PRESETS_CPP} -DDIR=${PROJECT_SOURCE_DIR}/presets
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_presets.cmake
  DEPENDS ${SEDONSET_PRESET_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_presets.cmake
  COMMENT "Embedding presets")
sedonset_library(sedonset_io src/io/config.cpp src/io/config_schema.cpp src/io/run_plan.cpp src/io/run_plan_extensions.cpp src/io/files.cpp src/io/run_output.cpp
                 src/io/bed_file.cpp src/io/checkpoint.cpp ${SEDONSET_PRESETS_CPP})
target_link_libraries(sedonset_io PUBLIC sedonset_protocol tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)

# One run, driven: engine from a plan, its protocol, its folder.
sedonset_library(sedonset_run src/run/run.cpp src/run/onset_run.cpp src/run/resume.cpp)
target_link_libraries(sedonset_run PUBLIC sedonset_io)

# An interpreter that has numpy and matplotlib (Debian python3-* packages live in
# /usr/bin/python3, which need not be the first python3 on PATH).
execute_process(COMMAND ${PROJECT_SOURCE_DIR}/scripts/find-python.sh OUTPUT_VARIABLE SEDONSET_PYTHON
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE SEDONSET_PYTHON_RC)
if(NOT SEDONSET_PYTHON_RC EQUAL 0)
  set(SEDONSET_PYTHON "")
endif()

# Threshold search, fits of Θc, published Shields curves: pure functions of numbers.
sedonset_library(sedonset_analysis src/analysis/shields_fits.cpp src/analysis/threshold_search.cpp
                 src/analysis/power_fits.cpp src/analysis/weibull.cpp src/analysis/arrest_hazard.cpp src/analysis/hazard_search.cpp
                 src/analysis/lift_fit.cpp src/analysis/bed_profiles.cpp src/analysis/phi_layers.cpp)
target_link_libraries(sedonset_analysis PUBLIC sedonset_core fmt::fmt)

# Studies: ensembles of runs on worker threads, or on MPI ranks (Open MPI from Debian).
find_package(MPI COMPONENTS CXX)
option(SEDONSET_MPI "Build the MPI executor for studies under mpirun" ${MPI_CXX_FOUND})
# The plot package python/sedonset_plots/, carried inside the binary (study/plots.cpp).
set(SEDONSET_PLOTS_CPP ${PROJECT_BINARY_DIR}/generated/plot_package.cpp)
file(GLOB SEDONSET_PLOTS_PY CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/sedonset_plots/*.py)
add_custom_command(
  OUTPUT ${SEDONSET_PLOTS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SEDONSET_PLOTS_CPP} -DDIR=${PROJECT_SOURCE_DIR}/python/sedonset_plots
          -DNAME=kPlotPackage -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${SEDONSET_PLOTS_PY} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the plot package")
set(SEDONSET_STUDY_SOURCES src/study/run_task.cpp src/study/executor.cpp src/study/study_runner.cpp
    src/study/levels.cpp src/study/plots.cpp src/study/threshold_study.cpp src/study/threshold_hazard.cpp src/study/search_replay.cpp src/study/onset_study.cpp
    src/study/comparison_studies.cpp src/study/vary.cpp src/study/plateau_study.cpp src/study/study_setup.cpp ${SEDONSET_PLOTS_CPP})
if(SEDONSET_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "SEDONSET_MPI=ON but no MPI found: apt-get install libopenmpi-dev openmpi-bin")
  endif()
  list(APPEND SEDONSET_STUDY_SOURCES src/study/mpi_executor.cpp)
else()
  list(APPEND SEDONSET_STUDY_SOURCES src/study/no_mpi.cpp)
endif()
sedonset_library(sedonset_study ${SEDONSET_STUDY_SOURCES})
target_link_libraries(sedonset_study PUBLIC sedonset_run sedonset_analysis)
target_compile_definitions(sedonset_study PRIVATE SEDONSET_BUILD_PYTHON="${SEDONSET_PYTHON}")
if(SEDONSET_MPI)
  target_link_libraries(sedonset_study PUBLIC MPI::MPI_CXX)
endif()

sedonset_library(sedonset_cli apps/cli.cpp apps/command.cpp apps/study_args.cpp apps/cmd_run.cpp apps/cmd_params.cpp
                 apps/cmd_preset.cpp apps/cmd_bench.cpp apps/cmd_config.cpp apps/cmd_keys.cpp apps/cmd_study.cpp
                 apps/cmd_phi_layers.cpp apps/cmd_mu_eff.cpp apps/cmd_profiles.cpp apps/cmd_weibull.cpp apps/cmd_plot.cpp)
target_link_libraries(sedonset_cli PUBLIC sedonset_study CLI11::CLI11)
# CLI11 2.1 (Debian 12) is header-only and every file that includes it compiles its
# global validators again (18 s per file under ASan here): the commands are built as two
# unity files, so that happens twice instead of fifteen times.
set_target_properties(sedonset_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
add_executable(sedonset apps/main.cpp)
target_link_libraries(sedonset PRIVATE sedonset_cli)
target_compile_options(sedonset PRIVATE ${SEDONSET_WARNINGS})

# `import sedonset` from build/python with the interpreter that has numpy (README "Python").
# SEDONSET_MODULE_PYTHON: the interpreter the module is built for (setup.py passes the one
# that runs pip); by default the one that has numpy.
if(NOT SEDONSET_MODULE_PYTHON)
  set(SEDONSET_MODULE_PYTHON "${SEDONSET_PYTHON}")
endif()
if(SEDONSET_PYTHON_MODULE AND SEDONSET_MODULE_PYTHON)
  set(PYTHON_EXECUTABLE ${SEDONSET_MODULE_PYTHON})
  find_package(pybind11 CONFIG)
  if(NOT pybind11_FOUND)
    message(WARNING "no pybind11 (apt-get install pybind11-dev python3-dev): the Python module is not built")
    set(SEDONSET_PYTHON_MODULE OFF)
  else()
    pybind11_add_module(sedonset_python NO_EXTRAS python/sedonset_module.cpp)
    set_target_properties(sedonset_python PROPERTIES OUTPUT_NAME sedonset LIBRARY_OUTPUT_DIRECTORY
                                                                           ${PROJECT_BINARY_DIR}/python)
    target_link_libraries(sedonset_python PRIVATE sedonset_cli)
    target_include_directories(sedonset_python PRIVATE ${PROJECT_SOURCE_DIR}/apps)
    target_compile_definitions(sedonset_python PRIVATE SEDONSET_VERSION="${PROJECT_VERSION}")
  endif()
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# libFuzzer (clang only): `make test` builds this in its own folder (build-fuzz) and runs
# it on fuzz/corpus. Every library is instrumented (fuzzer-no-link, ASan, UBSan).
option(SEDONSET_FUZZ "Build the libFuzzer target sedonset_fuzz (clang)" OFF)
if(SEDONSET_FUZZ)
  add_executable(sedonset_fuzz fuzz/fuzz_inputs.cpp)
  target_link_libraries(sedonset_fuzz PRIVATE sedonset_io)
  target_compile_options(sedonset_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(sedonset_fuzz PRIVATE -fsanitize=fuzzer)
endif()

# Bisection against the hazard-guided search on recorded studies (docs/STUDIES.md).
add_executable(sedonset_replay bench/validation/search_replay.cpp)
target_link_libraries(sedonset_replay PRIVATE sedonset_study CLI11::CLI11)
target_compile_options(sedonset_replay PRIVATE ${SEDONSET_WARNINGS})

option(SEDONSET_BENCH "Build the benchmarks" ON)
if(SEDONSET_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(sedonset_bench bench/perf/bench_engine.cpp)
  target_link_libraries(sedonset_bench PRIVATE sedonset_io benchmark::benchmark)
  # A diagnostic of settling and of the contact passes' speed (docs/PERFORMANCE.md).
  add_executable(sedonset_settling bench/perf/settling.cpp)
  target_link_libraries(sedonset_settling PRIVATE sedonset_io)
  target_compile_options(sedonset_settling PRIVATE ${SEDONSET_WARNINGS})
endif()
