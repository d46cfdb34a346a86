cmake_minimum_required(VERSION 3.16)
project(gisym VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GISYM_BUILD_TESTS "Build the C++ unit tests" ON)
option(GISYM_FUZZ "Build the libFuzzer target gisym_fuzz_read_mesh (needs clang; scripts/fuzz)" OFF)
# The instruction set, one fixed target for every machine: the same instructions give the same
# floating-point results on every CPU that runs them, so the maps do not depend on the CPU
# (docs/development.md, "Reproducibility"; the cost of each target: benchmarks/cross_target.md).
# x86-64-v3 (AVX2 and FMA: Intel since 2013's Haswell, AMD since 2015's Excavator) is the default;
# x86-64-v2 runs on older CPUs; native is the building CPU's own, whose maps may differ from
# other CPUs'. The flag is part of gisym's interface: Eigen objects cross it, and Eigen's
# allocation alignment follows the instruction set, so every user of the library is compiled
# with it too.
set(GISYM_ARCH "x86-64-v3" CACHE STRING "Instruction set to compile for (-march): x86-64-v3, x86-64-v2 or native")
set_property(CACHE GISYM_ARCH PROPERTY STRINGS x86-64-v3 x86-64-v2 native)
if(NOT GISYM_ARCH MATCHES "^(x86-64-v3|x86-64-v2|native)$")
  message(FATAL_ERROR "GISYM_ARCH must be x86-64-v3, x86-64-v2 or native (not '${GISYM_ARCH}')")
endif()
if(NOT GISYM_ARCH STREQUAL "native" AND NOT CMAKE_CROSSCOMPILING)
  # A build for a target this CPU lacks would stop with an illegal instruction in every test.
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"${GISYM_ARCH}\") ? 0 : 1; }" GISYM_CPU_RUNS_${GISYM_ARCH})
  if(NOT GISYM_CPU_RUNS_${GISYM_ARCH})
    message(FATAL_ERROR "This CPU cannot run code compiled for ${GISYM_ARCH}: configure with -DGISYM_ARCH=x86-64-v2 "
                        "(its maps may differ from the default build's; README, Reproducibility)")
  endif()
endif()
# -march=native also tunes for the CPU; the fixed targets tune for none (generic), so that the
# code generated is the same on every building machine. Eigen's fast float square root uses
# the CPU's approximate reciprocal square root, which differs between vendors: off.
set(GISYM_ARCH_FLAGS -march=${GISYM_ARCH})
set(GISYM_ARCH_DEFINITIONS EIGEN_FAST_MATH=0)

# Dependencies: all from Debian 12's packages (scripts/setup installs them). OpenMesh's config
# files ask for a policy version older than CMake 4 still supports; give them the oldest it does
# (Debian 12's own CMake, 3.25, needs nothing).
if(CMAKE_VERSION VERSION_GREATER_EQUAL 4.0 AND NOT DEFINED CMAKE_POLICY_VERSION_MINIMUM)
  set(CMAKE_POLICY_VERSION_MINIMUM 3.5)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # indexed views, X(rows, Eigen::all)
find_package(Spectra REQUIRED)
find_package(OpenMesh REQUIRED)           # no version file is shipped: no version argument
# CGAL 5.5 finds Boost with CMake's FindBoost module, which CMake 3.30 removed in favour of
# Boost's own config file (policy CMP0167; CGAL's config resets policies, hence the default);
# Debian 12's Boost ships one.
set(CMAKE_POLICY_DEFAULT_CMP0167 NEW)
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
find_package(FlannHeaders REQUIRED)      # FLANN's C++ API is header-only
find_package(Cholmod REQUIRED)           # SuiteSparse 5.12 ships no CMake config
find_package(Threads REQUIRED)           # parallel_for

# Shared, so that consumers of the installed package need only Eigen (the rest stays private).
add_library(gisym SHARED
  src/read_mesh.cpp
  src/point_cloud_surface.cpp
  src/mesh_file_checks.cpp
  src/validate_mesh.cpp
  src/simplify_mesh.cpp
  src/memory_estimate.cpp
  src/edge_graph.cpp
  src/laplacian.cpp
  src/point_cloud_laplacian.cpp
  src/laplace_spectrum.cpp
  src/refine_spectrum.cpp
  src/restricted_signature.cpp
  src/fixed_blocking.cpp
  src/parallel.cpp
  src/nearest_neighbors.cpp
  src/sign_sequence.cpp
  src/negative_eigenfunctions.cpp
  src/pair_rotation.cpp
  src/symmetry_detection.cpp
  src/correspondence.cpp
  src/orientation_features.cpp
  src/map_refinement.cpp
  src/mesh_transfer.cpp
  src/geodesic_distortion.cpp
  src/fixed_region.cpp
  src/feature_seeds.cpp
  src/symmetry_group.cpp
  src/detector.cpp
  src/options.cpp
  src/report.cpp
  src/symmetry_colors.cpp
  src/heat_geodesics.cpp
  src/evaluation.cpp
)
add_library(gisym::gisym ALIAS gisym)
target_include_directories(gisym PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(gisym
  PUBLIC Eigen3::Eigen
  PRIVATE Spectra::Spectra OpenMeshCore CGAL::CGAL CGAL::Eigen3_support
          gisym_flann_headers gisym_cholmod Threads::Threads)
target_compile_definitions(gisym PRIVATE GISYM_VERSION="${PROJECT_VERSION}" GISYM_ARCH="${GISYM_ARCH}")
target_compile_options(gisym PUBLIC ${GISYM_ARCH_FLAGS})
target_compile_definitions(gisym PUBLIC ${GISYM_ARCH_DEFINITIONS})
set_target_properties(gisym PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(gisym_cli src/cli/main.cpp)
set_target_properties(gisym_cli PROPERTIES OUTPUT_NAME gisym)
target_link_libraries(gisym_cli PRIVATE gisym)
target_compile_definitions(gisym_cli PRIVATE GISYM_VERSION="${PROJECT_VERSION}" GISYM_ARCH="${GISYM_ARCH}")

# The Python package's module gisym._core (nanobind): `pip install .` builds it through
# scikit-build-core (pyproject.toml), which sets SKBUILD and installs only the package.
option(GISYM_PYTHON "Build the Python module gisym._core (needs nanobind)" OFF)
if(GISYM_PYTHON OR SKBUILD)
  find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC src/python/module.cpp)
  target_link_libraries(_core PRIVATE gisym)
  nanobind_add_stub(_core_stub MODULE _core OUTPUT _core.pyi PYTHON_PATH $<TARGET_FILE_DIR:_core> DEPENDS _core)
endif()
if(SKBUILD)
  # The wheel: the package's module, the library beside it, the module's stub.
  set_target_properties(_core gisym PROPERTIES INSTALL_RPATH "$ORIGIN")
  install(TARGETS _core gisym LIBRARY DESTINATION gisym)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION gisym)
  return()
endif()

if(GISYM_BUILD_TESTS)
  enable_testing()
  add_executable(gisym_unit_tests tests/unit_tests.cpp)
  target_link_libraries(gisym_unit_tests PRIVATE gisym CGAL::CGAL)
  add_test(NAME unit_tests COMMAND gisym_unit_tests)
endif()

if(GISYM_FUZZ)
  # The read-and-validate path only, compiled into the target itself so that all of it is
  # instrumented (OpenMesh's library is not).
  add_executable(gisym_fuzz_read_mesh tests/fuzz/fuzz_read_mesh.cpp
    src/read_mesh.cpp src/mesh_file_checks.cpp src/validate_mesh.cpp)
  target_include_directories(gisym_fuzz_read_mesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(gisym_fuzz_read_mesh PRIVATE Eigen3::Eigen OpenMeshCore)
  target_compile_options(gisym_fuzz_read_mesh PRIVATE -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(gisym_fuzz_read_mesh PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# Install and export gisym::gisym so that other projects can find_package(gisym).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(gisym_cli PROPERTIES INSTALL_RPATH "${CMAKE_INSTALL_FULL_LIBDIR}")
install(TARGETS gisym gisym_cli EXPORT gisymTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/gisym DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gisymTargets NAMESPACE gisym:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gisym)
configure_package_config_file(cmake/gisymConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gisymConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gisym)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gisymConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gisymConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gisymConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gisym)
