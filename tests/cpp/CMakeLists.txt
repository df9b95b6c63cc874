# One doctest executable per layer: tests/cpp/test_<layer>_*.cpp, plus main.cpp.
find_package(doctest REQUIRED)

function(iaofc_layer_tests layer)
  file(GLOB _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_${layer}_*.cpp")
  if(NOT _src)
    return()
  endif()
  add_executable(test_${layer} main.cpp ${_src})
  target_link_libraries(test_${layer} PRIVATE iaofc_${layer} doctest::doctest)
  target_compile_definitions(test_${layer} PRIVATE
    IAOFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One ctest per layer executable (doctest reports every case itself);
  # doctest_discover_tests mis-parses test names containing brackets.
  add_test(NAME ${layer} COMMAND test_${layer} --no-intro=true)
  # Again on the baseline (non-AVX2) kernels, which an AVX2 machine would otherwise never run:
  # the pinned hashes must hold there too (core/cpu.hpp).
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
    add_test(NAME "${layer}: baseline kernels" COMMAND test_${layer} --no-intro=true)
    set_tests_properties("${layer}: baseline kernels" PROPERTIES ENVIRONMENT "IAOFC_NO_AVX2=1")
  endif()
endfunction()

iaofc_layer_tests(fuzzy)
if(NOT IAOFC_FUZZY_ONLY)
  iaofc_layer_tests(optim)
  iaofc_layer_tests(sim)
  iaofc_layer_tests(tuning)
endif()

# The embedded example is an outside project: install the core into a staging
# prefix, configure examples/embedded against it with find_package(iaofc), build
# and run it on the paper's controller.
if(NOT IAOFC_SANITIZE)
  add_test(NAME "embedded: find_package(iaofc) example builds and runs"
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/embedded
      -P ${CMAKE_CURRENT_SOURCE_DIR}/embedded_example.cmake)
endif()
