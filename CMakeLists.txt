cmake_minimum_required(VERSION 3.18...3.31)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/iaofc_version.cmake)  # IAOFC_VERSION, from pyproject.toml
project(iaofc VERSION ${IAOFC_VERSION} LANGUAGES CXX)

# Layers (see docs/development.md): fuzzy <- sim <- tuning, optim <- tuning.
# iaofc::fuzzy is the embeddable engine: standard library and Eigen only.
option(IAOFC_PYTHON "Build the Python extension module iaofc._core" OFF)
option(IAOFC_BUILD_TESTS "Build the C++ test suite (doctest, ctest)" OFF)
option(IAOFC_SANITIZE "Build everything with ASan + UBSan" OFF)
option(IAOFC_FUZZY_ONLY "Build only the embeddable fuzzy engine (no Box2D, no OpenMP)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(IAOFC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

# One static library per layer; sources are every .cpp in the layer's folder.
function(iaofc_layer name)
  file(GLOB _src CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/cpp/iaofc/${name}/*.cpp")
  add_library(iaofc_${name} STATIC ${_src})
  add_library(iaofc::${name} ALIAS iaofc_${name})
  set_target_properties(iaofc_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME iaofc_${name})
  target_include_directories(iaofc_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(iaofc_${name} PRIVATE -Wall -Wextra
    $<$<CONFIG:Release>:-O3>)
endfunction()

iaofc_layer(fuzzy)
target_link_libraries(iaofc_fuzzy PUBLIC Eigen3::Eigen)

if(NOT IAOFC_FUZZY_ONLY)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  find_package(box2d 2.4 CONFIG REQUIRED)
  find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

  iaofc_layer(optim)
  # Random123 (header-only, no CMake package) by its path here; the package config finds it again
  # on the consumer's machine (cmake/iaofcConfig.cmake.in).
  target_include_directories(iaofc_optim SYSTEM PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)
  target_link_libraries(iaofc_optim PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)

  iaofc_layer(sim)
  target_link_libraries(iaofc_sim PUBLIC iaofc_fuzzy box2d::box2d OpenMP::OpenMP_CXX)
  # The laser's beam and noise loops vectorise only when sqrt need not set errno and compares
  # may be speculated; neither changes a computed value. No FMA contraction: the AVX2 and
  # baseline kernels of its beam loops must compute the same bits.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${PROJECT_SOURCE_DIR}/cpp/iaofc/sim/laser.cpp PROPERTIES
      COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off;-Wno-psabi")
    # DWA and its nearest distances: no FMA contraction, so that the AVX2 and baseline kernels and
    # a plain loop give the same bits; sqrt need not set errno (its arguments are never negative).
    set_source_files_properties(${PROJECT_SOURCE_DIR}/cpp/iaofc/sim/nearest_points.cpp
      ${PROJECT_SOURCE_DIR}/cpp/iaofc/sim/dwa.cpp PROPERTIES
      COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
  endif()
  target_include_directories(iaofc_sim SYSTEM PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)

  iaofc_layer(tuning)
  target_link_libraries(iaofc_tuning PUBLIC iaofc_fuzzy iaofc_optim iaofc_sim)
endif()

# ---- install: headers, libraries and a CMake package (find_package(iaofc)) ----
# `cmake --install <build>` installs this C++ package (component dev); the wheel installs only
# the component python (pyproject.toml: install.components).
set(_layers fuzzy)
if(NOT IAOFC_FUZZY_ONLY)
  list(APPEND _layers optim sim tuning)
endif()
# Headers that only the library's own sources include (no installed header needs them).
set(IAOFC_INTERNAL_HEADERS fuzzy/aggregate.hpp fuzzy/defuzz_type1.hpp core/number_text.hpp core/cpu.hpp
    sim/flat_tree.hpp sim/box2d_access.hpp)
if(IAOFC_FUZZY_ONLY)
  list(APPEND IAOFC_INTERNAL_HEADERS core/counter_stream.hpp)  # needs Random123; for optim and sim
endif()
set(_internal_patterns)
foreach(h IN LISTS IAOFC_INTERNAL_HEADERS)
  list(APPEND _internal_patterns PATTERN ${h} EXCLUDE)
endforeach()
# core/: the header-only floor every layer shares (standard library only), installed with
# the public headers that include it.
foreach(layer IN LISTS _layers ITEMS core)
  install(DIRECTORY cpp/iaofc/${layer} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/iaofc
          COMPONENT dev FILES_MATCHING PATTERN "*.hpp" ${_internal_patterns})
  if(TARGET iaofc_${layer})
    install(TARGETS iaofc_${layer} EXPORT iaofcTargets COMPONENT dev
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
endforeach()
include(CMakePackageConfigHelpers)
set(IAOFC_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/iaofc)
if(IAOFC_FUZZY_ONLY)
  set(IAOFC_HAS_SIM OFF)
else()
  set(IAOFC_HAS_SIM ON)
endif()
configure_package_config_file(cmake/iaofcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/iaofcConfig.cmake INSTALL_DESTINATION ${IAOFC_CONFIG_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/iaofcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT iaofcTargets NAMESPACE iaofc:: DESTINATION ${IAOFC_CONFIG_DIR} COMPONENT dev)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/iaofcConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/iaofcConfigVersion.cmake
        DESTINATION ${IAOFC_CONFIG_DIR} COMPONENT dev)

# ---- Python extension ----
if(IAOFC_PYTHON)
  if(IAOFC_FUZZY_ONLY)
    message(FATAL_ERROR "IAOFC_PYTHON needs the full core (IAOFC_FUZZY_ONLY=OFF)")
  endif()
  find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  file(GLOB _bind_src CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/bindings/*.cpp")
  nanobind_add_module(_core NB_STATIC ${_bind_src})
  target_link_libraries(_core PRIVATE iaofc_fuzzy iaofc_optim iaofc_sim iaofc_tuning)
  target_compile_definitions(_core PRIVATE IAOFC_VERSION_STRING="${PROJECT_VERSION}")
  # The component python is the wheel's (EXCLUDE_FROM_ALL: a plain `cmake --install` installs
  # the C++ package only). Outside scikit-build the module lands in <build>/iaofc/ so that
  # PYTHONPATH=python:<build> imports it (python/iaofc extends its __path__).
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/iaofc)
  install(TARGETS _core LIBRARY DESTINATION . COMPONENT python EXCLUDE_FROM_ALL)
  # Typed stubs, generated by importing the built module (not possible under
  # ASan without preloading its runtime, so the sanitizer build skips them).
  if(NOT IAOFC_SANITIZE)
    set(_stub_dir ${CMAKE_BINARY_DIR}/iaofc/_core)
    set(_stubs ${_stub_dir}/__init__.pyi)
    foreach(area fuzzy optim sim tuning)
      list(APPEND _stubs ${_stub_dir}/${area}.pyi)
    endforeach()
    nanobind_add_stub(_core_stub MODULE iaofc._core RECURSIVE
      OUTPUT_PATH ${CMAKE_BINARY_DIR}/iaofc OUTPUT ${_stubs}
      PYTHON_PATH ${PROJECT_SOURCE_DIR}/python ${CMAKE_BINARY_DIR} DEPENDS _core)
    install(FILES ${_stubs} DESTINATION _core COMPONENT python EXCLUDE_FROM_ALL)
  endif()
endif()

# ---- tests ----
if(IAOFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
