# Builds the embeddable engine alone (IAOFC_FUZZY_ONLY: no Box2D, no OpenMP, no
# Python), installs it into a staging prefix, then builds examples/embedded as an
# outside project with find_package(iaofc) and runs it on the paper's controller.
# Invoked by ctest with SOURCE_DIR, BUILD_DIR, WORK_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/core -DCMAKE_BUILD_TYPE=Release
    -DIAOFC_FUZZY_ONLY=ON -DIAOFC_PYTHON=OFF -DIAOFC_BUILD_TESTS=OFF)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/core -j 2)
# A plain install, as CMake users expect (no --component).
run(${CMAKE_COMMAND} --install ${WORK_DIR}/core --prefix ${prefix})
if(EXISTS ${prefix}/include/box2d)
  message(FATAL_ERROR "the fuzzy-only install must not carry Box2D")
endif()
foreach(h iaofc/fuzzy/fuzzy.hpp iaofc/fuzzy/fis_format.hpp iaofc/fuzzy/fuzzy_system.hpp)
  if(NOT EXISTS ${prefix}/include/${h})
    message(FATAL_ERROR "the install lacks the public header ${h}")
  endif()
endforeach()
# Internal headers (only the library's sources include them) stay out of the install.
if(EXISTS ${prefix}/include/iaofc/fuzzy/aggregate.hpp)
  message(FATAL_ERROR "the install carries the internal header iaofc/fuzzy/aggregate.hpp")
endif()
# Every iaofc header an installed header includes is installed too (core/ with fuzzy/).
file(GLOB_RECURSE installed RELATIVE ${prefix}/include ${prefix}/include/iaofc/*.hpp)
foreach(h IN LISTS installed)
  file(STRINGS ${prefix}/include/${h} includes REGEX "^#include \"iaofc/")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" inc "${line}")
    if(NOT EXISTS ${prefix}/include/${inc})
      message(FATAL_ERROR "the installed ${h} includes ${inc}, which is not installed")
    endif()
  endforeach()
endforeach()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/embedded -B ${WORK_DIR}/example
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example)
find_program(steer NAMES steer PATHS ${WORK_DIR}/example NO_DEFAULT_PATH REQUIRED)
# Goal straight ahead, obstacles far: the controller must not steer hard.
run(${steer} ${SOURCE_DIR}/python/iaofc/data/paper_table1.fis 1.0 1.0 1.0 0.0 0.0 0.8)
message(STATUS "steer output: ${LAST_OUTPUT}")
if(NOT LAST_OUTPUT MATCHES "steer")
  message(FATAL_ERROR "unexpected output from the example: ${LAST_OUTPUT}")
endif()
