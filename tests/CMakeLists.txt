find_package(GTest REQUIRED)
include(GoogleTest)
set(MPIRUN mpirun --allow-run-as-root --oversubscribe -np 2)

# A GoogleTest program on the library (test_main.cpp and SOURCES), compiled
# with the library's precompiled headers.
function(add_test_program name)
  add_executable(${name} test_main.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE heartlib GTest::gtest)
  target_precompile_headers(${name} REUSE_FROM heartlib)
endfunction()

# Pieces with closed forms, no mesh.
add_test_program(unit_tests test_config.cpp test_mesh_quality.cpp
                 test_aha_segments.cpp test_generic_anatomy.cpp test_circulation.cpp
                 test_time_scheme.cpp test_ejection_fraction.cpp test_anatomy_volumes.cpp
                 test_breath_holds.cpp)
add_test(NAME unit COMMAND unit_tests)

# The generic anatomy on meshes, serial and on two ranks.
add_test_program(heart_model_tests test_heart_model.cpp)
add_test(NAME heart_model COMMAND heart_model_tests)
add_test(NAME heart_model_mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:heart_model_tests>)

# The mechanics core, serial and on two ranks (the LV studies of the mesh and
# the formulation serially: their figures, not their parallel code, are what
# they add; the sphere's closed form on two ranks too).
add_test_program(mechanics_tests test_mechanics.cpp)
add_test(NAME mechanics COMMAND mechanics_tests)
add_test(NAME mechanics_mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:mechanics_tests>
         --gtest_filter=-*AsTheRefinedMesh:*InflateANearlyIncompressible*)

# Heart beats, serial and on two ranks (the time convergence study serially).
add_test_program(heart_beat_tests test_heart_beat.cpp)
add_test(NAME heart_beat COMMAND heart_beat_tests)
add_test(NAME heart_beat_mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:heart_beat_tests>
                                      --gtest_filter=-TimeConvergence.*)

# The tangent of a beat against finite differences, serial and on two
# ranks. Serially only: Taylor-Hood, the longest (its two parts, P2 and a
# pressure field, are each checked on two ranks), the second and third of
# the three groups, and the Robin base, the kinks and the refinement against
# LU, whose code is the same on any number of ranks. Serially each case is a
# CTest test of its own ("beat_tangent:" and its name), so that CTest
# spreads them over the cores; COST 100 s places them all early (they take
# 10-65 s).
add_test_program(beat_tangent_tests test_beat_tangent.cpp)
gtest_discover_tests(beat_tangent_tests TEST_PREFIX "beat_tangent:" DISCOVERY_MODE PRE_TEST
                     PROPERTIES COST 100)
add_test(NAME beat_tangent_mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:beat_tangent_tests>
         --gtest_filter=-BeatTangent.OfTaylorHood*:*OfGroup.*/1:*OfGroup.*/2:*WithARobinBase*:*StrainRateKinks*:*RefinementAndFresh*)

# The images: geometry, and the shared examination where it is (skipped
# otherwise).
set(HEART_TEST_DATA ${CMAKE_SOURCE_DIR}/../shared/data CACHE PATH
    "folder of the shared test data (cine-patient1)")
add_test_program(imaging_tests test_imaging.cpp test_phantom_fit.cpp ellipsoid_phantom.cpp
                 test_synthetic_images.cpp test_affine_registration.cpp)
target_compile_definitions(imaging_tests PRIVATE HEART_TEST_DATA="${HEART_TEST_DATA}")
# The checks on the shared examination are tests of their own, reported as
# skipped (not passed) where it is absent.
add_test(NAME imaging COMMAND imaging_tests --gtest_filter=-SharedExamination.*)
add_test(NAME imaging_examination COMMAND imaging_tests --gtest_filter=SharedExamination.*)
set_tests_properties(imaging_examination PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
add_test(NAME fit_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fit_cli.py $<TARGET_FILE:heart>
                 ${HEART_TEST_DATA} inputs)
add_test(NAME fit_cli_examination
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fit_cli.py $<TARGET_FILE:heart>
                 ${HEART_TEST_DATA} examination)
set_tests_properties(fit_cli_examination PROPERTIES SKIP_RETURN_CODE 77)

# A small beat imaged as MRI, and fitted back (the synthetic round trip).
add_test(NAME image_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/image_cli.py $<TARGET_FILE:heart>)

# The command line: bad input, and the same figures serial and on two ranks.
add_test(NAME cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:heart>)
add_test(NAME cli_version
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_version.sh $<TARGET_FILE:heart>
                 ${CMAKE_SOURCE_DIR})
add_test(NAME mesh_serial_vs_mpi2
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serial_vs_mpi.py
                 $<TARGET_FILE:heart> mesh --set mesh.size_mm=5)
add_test(NAME inflate_serial_vs_mpi2
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serial_vs_mpi.py
                 $<TARGET_FILE:heart> inflate --set mesh.size_mm=6 --set load.steps=3)
add_test(NAME simulate_serial_vs_mpi2
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serial_vs_mpi.py
                 $<TARGET_FILE:heart> simulate --set geometry.kind=lv --set mesh.size_mm=9
                 --set time.period_ms=400 --set time.beats=2)
# A read mesh moved as a rigid body (base plane not normal to z) beats the
# same with the Robin base; the sliding base is refused there.
add_test(NAME rotated_mesh
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/rotated_mesh.py $<TARGET_FILE:heart>)
# The shipped healthy beat of the default heart against adult ranges.
add_test(NAME healthy_heart
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/healthy_heart.py $<TARGET_FILE:heart>
                 ${CMAKE_SOURCE_DIR}/meshes/healthy.toml)
add_test(NAME estimation_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/estimation_cli.py $<TARGET_FILE:heart>)
# Every field file opened with ParaView (pvbatch), serially and on two ranks;
# skipped where ParaView is not installed.
add_test(NAME paraview_views
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/paraview_views.py $<TARGET_FILE:heart>)
set_tests_properties(paraview_views PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(rotated_mesh healthy_heart PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
set_tests_properties(heart_model_mpi2 mechanics_mpi2 heart_beat_mpi2 beat_tangent_mpi2
                     estimation_cli paraview_views fit_cli fit_cli_examination image_cli
                     mesh_serial_vs_mpi2
                     inflate_serial_vs_mpi2 simulate_serial_vs_mpi2 PROPERTIES
                     PROCESSORS 2 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")

# The longest first (CTest's order where it has no timings of its own yet):
# seconds they take.
set_tests_properties(beat_tangent_mpi2 PROPERTIES COST 125)
set_tests_properties(heart_beat mechanics image_cli PROPERTIES COST 120)
set_tests_properties(estimation_cli PROPERTIES COST 90)
set_tests_properties(healthy_heart PROPERTIES COST 45)

# The checked-in reference of the configuration is the program's own.
add_test(NAME config_reference_is_current
         COMMAND bash -c "\"$0\" config | diff - \"$1\""
                 $<TARGET_FILE:heart> ${CMAKE_SOURCE_DIR}/meshes/default.toml)
