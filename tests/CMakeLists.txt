find_package(GTest REQUIRED)
include(GoogleTest)

# COST on the default suite's slowest tests (tens of seconds each) starts them first where ctest has
# no timings yet (a fresh build, as CI's), so that two cores share the work instead of one ending it.
#
# The default suite's unit and integration tests, and the cold path's slow regression scenes in an
# executable of their own under the label `regression` (ctest -L regression; the default suite,
# ./run_tests.sh, leaves them out).
set(GWFLOW_TEST_LIBRARIES gwflow_continuum gwflow_calibrate gwflow_coarsegrain gwflow_dem gwflow_io GTest::gtest_main gwflow_warnings)
add_executable(gwflow_tests
  test_closures.cpp test_case_file.cpp test_steady_problem.cpp test_grid.cpp test_continuation.cpp
  test_cold_path.cpp test_depth_stability.cpp test_profiles.cpp test_progress.cpp test_manufactured.cpp test_calibration.cpp
  test_coarsegrain.cpp test_dem.cpp test_closure_check.cpp test_transient.cpp test_long_wave.cpp
  test_wave_stability.cpp test_foam.cpp test_openfoam_preset.cpp test_closure_alternatives.cpp
  test_plane_shear.cpp test_plane2d_waves.cpp)
add_executable(gwflow_regression_tests test_cold_path_regression.cpp)
foreach(t gwflow_tests gwflow_regression_tests)
  target_compile_definitions(${t} PRIVATE GWFLOW_CASES_DIR="${PROJECT_SOURCE_DIR}/cases"
                                          GWFLOW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_link_libraries(${t} PRIVATE ${GWFLOW_TEST_LIBRARIES} tomlplusplus::tomlplusplus)
endforeach()
gtest_discover_tests(gwflow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The (x, z) model on PETSc: its own executable (it owns PETSc's initialisation), on 1 rank and on 2.
add_executable(gwflow_plane2d_tests test_plane2d.cpp)
target_compile_definitions(gwflow_plane2d_tests PRIVATE GWFLOW_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
find_package(MPI REQUIRED COMPONENTS C CXX)
target_link_libraries(gwflow_plane2d_tests PRIVATE gwflow_continuum GTest::gtest MPI::MPI_C MPI::MPI_CXX gwflow_warnings)
add_dependencies(gwflow_plane2d_tests gwflow_plane2d_petsc)
add_test(NAME plane2d.one_rank COMMAND $<TARGET_FILE:gwflow_plane2d_tests>)
add_test(NAME plane2d.two_ranks COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root -n 2 $<TARGET_FILE:gwflow_plane2d_tests>)
# gwflow run on a plane2d case, on 1 and 2 ranks, and its bad input.
add_test(NAME cli.plane2d COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_plane2d.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases ${MPIEXEC_EXECUTABLE})
add_test(NAME long.plane2d_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_plane2d.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases ${MPIEXEC_EXECUTABLE} four)
set_tests_properties(long.plane2d_ranks PROPERTIES LABELS long TIMEOUT 900)
gtest_discover_tests(gwflow_regression_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS regression)

# The key tables of docs/user-guide.md are `gwflow keys`'s output, to the byte.
# docs/user-guide.md's command block runs as written, in order (long: about an hour).
add_test(NAME long.docs_commands COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:gwflow>)
set_tests_properties(long.docs_commands PROPERTIES LABELS long TIMEOUT 7200)
add_test(NAME docs.keys_tables COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_keys_tables.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/docs/user-guide.md)

# The command line as a user meets it: each class of bad input is refused with exit status 2 and
# no output written; the two Table 1 cases write the four outputs.
add_test(NAME cli.bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
# gwflow sweep --resume: an interrupted sweep, resumed, is the uninterrupted one (but the timings).
add_test(NAME cli.sweep_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_resume.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
# The conventions a new user meets first: --version, a mistyped subcommand, flags in --help.
add_test(NAME cli.conventions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_conventions.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
# The output discipline: folders checked before any work, files staged and committed together.
add_test(NAME cli.output_discipline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_discipline.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME cli.solve_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_solve_outputs.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
# gwflow sweep: a chosen 23 of the stress sweep's cases (quick ones, of every outcome and verdict)
# in the default suite; the first 100-case sample of the sweep under the label `regression`.
add_test(NAME cli.sweep_small COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases chosen)
set_tests_properties(cli.sweep_small PROPERTIES TIMEOUT 900 COST 1000)
add_test(NAME regression.sweep_100 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases sample)
set_tests_properties(regression.sweep_100 PROPERTIES TIMEOUT 3000 COST 10000 LABELS regression)
# gwflow run (the transient case with its slope change) and gwflow stability on both Table 1 cases.
add_test(NAME cli.run_stability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_run.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
# gwflow foam: the OpenFOAM twin written and checked (default); run to steady state (long: minutes).
add_test(NAME cli.foam_write COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_foam.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
add_test(NAME long.foam_rigid COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_foam.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases run)
set_tests_properties(long.foam_rigid PROPERTIES LABELS long TIMEOUT 3600)
# OpenFOAM and closures.preset = openfoam agree (issue 7): the rigid case on 16 cells in the default
# suite (~40 s); both Table 1 cases on 62 cells as a long test (~20 min).
add_test(NAME cli.foam_agree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_foam_agree.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
set_tests_properties(cli.foam_agree PROPERTIES TIMEOUT 600 COST 700)
add_test(NAME long.foam_agree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_foam_agree.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases long)
set_tests_properties(long.foam_agree PROPERTIES LABELS long TIMEOUT 3600)
# The full stress test (1,000 cases, minutes): ctest -L long
add_test(NAME long.sweep_full COMMAND $<TARGET_FILE:gwflow> sweep ${PROJECT_SOURCE_DIR}/cases/sweeps/stress.toml --grid-check --out ${CMAKE_BINARY_DIR}/sweep_full)
# ~4.5 h on one core: its columns from rest get 640,000 steps, and the front-following start takes
# each wet failure 10–25 min in μf and up to ~30 more in ρs (docs/data/sweep.csv's solver time).
set_tests_properties(long.sweep_full PROPERTIES LABELS long TIMEOUT 28800)
# The front-following start on sweep case 106 (about 12 min).
add_test(NAME long.front_following COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/front_following_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
set_tests_properties(long.front_following PROPERTIES LABELS long TIMEOUT 3600)
# The nudge after a leg with no step, on sweep case 606 (about 11 min alone).
add_test(NAME long.front_following_nudge COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/front_following_nudge_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
set_tests_properties(long.front_following_nudge PROPERTIES LABELS long TIMEOUT 3600)
# The second path, in ρs, on sweep case 964 (the sweep's command as is, about 35 min alone).
add_test(NAME long.front_following_density COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/front_following_density_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
set_tests_properties(long.front_following_density PROPERTIES LABELS long TIMEOUT 5400)
if(TARGET gwflow_python)
  add_test(NAME python.module COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python.py ${PROJECT_SOURCE_DIR}/cases $<TARGET_FILE:gwflow>)
  set_tests_properties(python.module PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
# Coarse-graining a real LIGGGHTS run (a small steady chute, about a minute).
add_test(NAME cg.small_chute COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cg_small_chute.sh $<TARGET_FILE:gwflow> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cg.small_chute PROPERTIES TIMEOUT 600 COST 800)
# gwflow dem: the small chute to its steady state, its energy balance, and gwflow cg on its output.
if(GWFLOW_WITH_LIGGGHTS)
  add_test(NAME dem.small_chute COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_small_chute.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(dem.small_chute PROPERTIES TIMEOUT 900 COST 900)
endif()
if(GWFLOW_WITH_LIGGGHTS)
  add_test(NAME dem.collision COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_collision.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(dem.collision PROPERTIES TIMEOUT 300 COST 600)
  add_test(NAME dem.plane_shear COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_plane_shear.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(dem.plane_shear PROPERTIES TIMEOUT 300 COST 400)
  add_test(NAME dem.coupled COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_coupled.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(dem.coupled PROPERTIES TIMEOUT 600 COST 400)
  add_test(NAME dem.interrupt COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_interrupt.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(dem.interrupt PROPERTIES TIMEOUT 300)
  add_test(NAME dem.resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_resume.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(dem.resume PROPERTIES TIMEOUT 300 COST 300)
endif()
if(GWFLOW_WITH_LIGGGHTS)
  add_test(NAME long.dem_dry_series COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases series)
  add_test(NAME long.dem_saturated COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases saturated)
  add_test(NAME long.dem_pipeline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases pipeline)
  add_test(NAME long.dem_pipeline_saturated COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases pipeline_saturated)
  add_test(NAME long.dem_plane_shear_series COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases plane_shear_series)
  add_test(NAME long.rank_closures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_long.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases rank_closures)
  add_test(NAME long.dem_plane_shear_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_plane_shear_resume.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(long.dem_dry_series long.dem_plane_shear_series long.dem_saturated long.dem_pipeline long.dem_pipeline_saturated
                       long.rank_closures long.dem_plane_shear_resume PROPERTIES LABELS long TIMEOUT 3600)
endif()
# Closure checks on a stored coarse-grained DEM run.
# Every figure the continuum commands draw, from small runs: written, a PNG, readable in size.
add_test(NAME cli.figures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_figures.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME cli.closures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_closures.sh $<TARGET_FILE:gwflow> ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_SOURCE_DIR}/data)
# The Python calibration example on the stored DEM run: e_d comes out near 0.53 (the pipeline's
# 0.52 and the Θ-budget closure's 0.54 ± 0.07 on the same chute).
if(TARGET gwflow_python)
  add_test(NAME python.calibrate_from_dem COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/cases/python/calibrate_from_dem.py)
  set_tests_properties(python.calibrate_from_dem PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
                       PASS_REGULAR_EXPRESSION "e_d = 0\\.5[0-9]" WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
