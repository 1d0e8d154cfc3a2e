cmake_minimum_required(VERSION 3.16)
project(heart VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(DOLFINX REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(pugixml REQUIRED) # reading XDMF files
find_package(LAPACK REQUIRED) # the posterior's eigenvalues (through PETSc's prototypes)
# ITK for the images, only the modules used: the full set would pull in serial
# HDF5 (and MINC, DCMTK), which clashes with DOLFINx's MPI HDF5. Debian's
# ITKConfig.cmake still reads every enabled module's file before the requested
# ones, and ITKHDF5's looks for the serial HDF5 and warns of the clash: marked
# as read, it is skipped (none of the modules below needs it; their libraries
# are the same).
set(ITKHDF5_LOADED 1)
find_package(ITK REQUIRED COMPONENTS ITKIOGDCM ITKGDCM ITKIONIFTI ITKIOPNG ITKStatistics
             ITKSmoothing ITKThresholding ITKConnectedComponents ITKImageIntensity
             ITKImageGradient ITKBinaryMathematicalMorphology ITKDistanceMap
             ITKRegistrationMethodsv4 ITKMetricsv4 ITKOptimizersv4)
include(${ITK_USE_FILE}) # registers the image IO factories
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)

# UFL forms -> C kernels with FFCx, at build time. Debian's FFCx lives in the
# system interpreter, which may not be the python3 first on PATH. Forms with a
# displacement degree (a line "DEGREE = 1") are compiled once per degree, as
# NAME_p1 and NAME_p2, and those with a formulation (a line FORMULATION =
# "displacement") also as Taylor-Hood, NAME_th, and as stabilised P1/P1,
# NAME_ps. forms/material_points.py and forms/boundary_tags.py are modules the
# forms import; the variants and the kernels are left in build/forms, to read.
set(FFCX_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with FFCx")
set(FORMS laplace deformable_model)
set(DEGREE_FORMS cavity_volume fibres mechanics)
set(FORM_MODULES ${CMAKE_SOURCE_DIR}/forms/material_points.py
                 ${CMAKE_SOURCE_DIR}/forms/boundary_tags.py)
set(FORM_DIR ${CMAKE_BINARY_DIR}/forms)
file(MAKE_DIRECTORY ${FORM_DIR})
set(FORM_FILES)
foreach(form ${FORMS})
  list(APPEND FORM_FILES ${CMAKE_SOURCE_DIR}/forms/${form}.py)
endforeach()
foreach(form ${DEGREE_FORMS})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${CMAKE_SOURCE_DIR}/forms/${form}.py)
  file(READ ${CMAKE_SOURCE_DIR}/forms/${form}.py text)
  # A variant: its suffix, displacement degree and formulation.
  set(variants "p1 1 displacement" "p2 2 displacement")
  string(FIND "${text}" "FORMULATION = \"displacement\"" mixed)
  if(NOT mixed EQUAL -1)
    list(APPEND variants "th 2 taylor-hood" "ps 1 p1p1-stabilised")
  endif()
  foreach(variant_spec ${variants})
    separate_arguments(variant_spec)
    list(GET variant_spec 0 variant_name)
    list(GET variant_spec 1 degree)
    list(GET variant_spec 2 formulation)
    string(REPLACE "DEGREE = 1" "DEGREE = ${degree}" variant "${text}")
    string(REPLACE "FORMULATION = \"displacement\"" "FORMULATION = \"${formulation}\""
           variant "${variant}")
    # Written through a copy that changes only with its content, so that a
    # CMake run does not make FFCx and the kernels' compile run again.
    file(WRITE ${FORM_DIR}/${form}_${variant_name}.py.in "${variant}")
    configure_file(${FORM_DIR}/${form}_${variant_name}.py.in ${FORM_DIR}/${form}_${variant_name}.py
                   COPYONLY)
    list(APPEND FORM_FILES ${FORM_DIR}/${form}_${variant_name}.py)
  endforeach()
endforeach()
set(FORM_SOURCES)
foreach(file ${FORM_FILES})
  get_filename_component(name ${file} NAME_WE)
  add_custom_command(
    OUTPUT ${FORM_DIR}/${name}.c ${FORM_DIR}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_SOURCE_DIR}/forms
            ${FFCX_PYTHON} -m ffcx ${file} -o ${FORM_DIR}
    DEPENDS ${file} ${FORM_MODULES}
    COMMENT "FFCx: ${name}" VERBATIM)
  list(APPEND FORM_SOURCES ${FORM_DIR}/${name}.c)
endforeach()
# The kernels repeat pow(J, -2/3) and its kin many times; without errno the
# compiler may evaluate each once.
set_source_files_properties(${FORM_SOURCES} PROPERTIES COMPILE_OPTIONS "-fno-math-errno")

file(GLOB_RECURSE LIBRARY_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/cpp/*.cpp)
list(FILTER LIBRARY_SOURCES EXCLUDE REGEX ".*/cpp/app/main\\.cpp$")
list(FILTER LIBRARY_SOURCES EXCLUDE REGEX ".*/cpp/imaging/.*")
file(GLOB IMAGING_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cpp/imaging/*.cpp)

# The git commit of the sources, for `heart --version` and every summary.json.
set(GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${GENERATED_DIR}/git_commit.h -P ${CMAKE_SOURCE_DIR}/scripts/git_commit.cmake
  BYPRODUCTS ${GENERATED_DIR}/git_commit.h
  COMMENT "git commit of the sources" VERBATIM)
set_source_files_properties(${CMAKE_SOURCE_DIR}/cpp/io/provenance.cpp PROPERTIES
                            COMPILE_DEFINITIONS "HEART_VERSION=\"${PROJECT_VERSION}\"")

add_library(heartlib ${LIBRARY_SOURCES} ${FORM_SOURCES})
add_dependencies(heartlib git_commit)
target_include_directories(heartlib PUBLIC ${CMAKE_SOURCE_DIR}/cpp
                                           ${FORM_DIR}
                                           ${GMSH_INCLUDE_DIR})
target_include_directories(heartlib PRIVATE ${GENERATED_DIR})
target_link_libraries(heartlib PUBLIC dolfinx tomlplusplus::tomlplusplus
                      CLI11::CLI11 nlohmann_json::nlohmann_json
                      spdlog::spdlog pugixml::pugixml LAPACK::LAPACK ${GMSH_LIBRARY})
set_source_files_properties(${FORM_SOURCES} PROPERTIES COMPILE_FLAGS "-w")
target_compile_options(heartlib PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wno-comment>)
# Parsing DOLFINx's headers takes about 8 s of each file's compile: parsed
# once, for the library and the tests (tests/CMakeLists.txt). The kernels are C.
target_precompile_headers(heartlib PRIVATE <dolfinx.h> <dolfinx/fem/petsc.h> <dolfinx/la/petsc.h>)
set_source_files_properties(${FORM_SOURCES} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

# The images (ITK): its headers stay inside this target; its interface is
# plain data (of cpp/imaging's headers, only itk_images.h, which its own
# sources share, includes ITK).
add_library(heartimaging ${IMAGING_SOURCES})
target_include_directories(heartimaging PUBLIC ${CMAKE_SOURCE_DIR}/cpp)
target_link_libraries(heartimaging PRIVATE ${ITK_LIBRARIES}
                      PUBLIC nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_options(heartimaging PRIVATE -Wall -Wextra)
target_link_libraries(heartlib PUBLIC heartimaging)

add_executable(heart cpp/app/main.cpp)
target_link_libraries(heart PRIVATE heartlib)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
