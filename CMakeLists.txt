cmake_minimum_required(VERSION 3.22)
project(mocca VERSION 0.1.0 LANGUAGES CXX)

# mocca: momentum-centred planning and control for torque-controlled humanoids.
# Every dependency is a Debian package found by CMake (see DESIGN.md and scripts/setup.sh).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOCCA_BUILD_TESTS "Build the test suite" ON)
option(MOCCA_BUILD_BENCH "Build the benchmarks" ON)
option(MOCCA_WERROR "Treat warnings as errors" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer (gcc or clang), for the unit tests
# (scripts/setup.sh test builds them so in build-asan; docs/conventions.md, "Checks in CI").
option(MOCCA_SANITIZE "Build with -fsanitize=address,undefined" OFF)

add_compile_options(-Wall -Wextra)
if(MOCCA_WERROR)
  add_compile_options(-Werror)
endif()
if(MOCCA_SANITIZE)
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_options(${sanitize} -fno-omit-frame-pointer)
  add_link_options(${sanitize})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the sweep jobs' keys
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)

# The source tree's absolute path, so that tests and the CLI find shipped files from any directory.
set(MOCCA_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(MOCCA_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared")

# mocca_module(NAME DEPS ... PRIVATE_DEPS ...): a static library built from src/NAME/*.cpp,
# headers in include/mocca/NAME. DEPS are what its public headers include (PUBLIC links, passed on
# to its users), PRIVATE_DEPS what only its sources include. The lists must equal the #include
# graph and follow DESIGN.md's layering: scripts/check_deps.py checks both (ctest deps.check).
# A module without sources is an INTERFACE library: all its dependencies are DEPS.
function(mocca_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp")
  if(NOT srcs)
    # A module that is headers only (or not written yet).
    add_library(mocca_${name} INTERFACE)
    target_include_directories(mocca_${name} INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
    target_link_libraries(mocca_${name} INTERFACE ${M_DEPS})
    return()
  endif()
  add_library(mocca_${name} STATIC ${srcs})
  target_include_directories(mocca_${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(mocca_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_definitions(mocca_${name} PRIVATE MOCCA_SOURCE_DIR="${MOCCA_SOURCE_DIR}")
endfunction()

# Bottom first (DESIGN.md's layers; scripts/check_deps.py says which module may include which).
mocca_module(common DEPS Eigen3::Eigen yaml-cpp)
mocca_module(qp DEPS Eigen3::Eigen)
mocca_module(io DEPS Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE_DEPS mocca_common)
# The HQP problem file (JSON) next to qp, and qp's test fixtures (random hierarchies, the
# reference cascade, the fuzzer): tests, benchmarks and `mocca qp` link them, no product module
# does.
mocca_module(qpfile DEPS mocca_qp nlohmann_json::nlohmann_json PRIVATE_DEPS mocca_common mocca_io)
mocca_module(testing DEPS mocca_qp nlohmann_json::nlohmann_json
             PRIVATE_DEPS mocca_common mocca_qpfile)
# The video renderer (MuJoCo offscreen + EGL -> ffmpeg): its own library, so that the plain
# writers of io do not drag MuJoCo and EGL in.
mocca_module(video DEPS mujoco::mujoco PRIVATE_DEPS mocca_io PkgConfig::EGL)
mocca_module(robot DEPS Eigen3::Eigen mujoco::mujoco PRIVATE_DEPS mocca_common)
mocca_module(contact DEPS Eigen3::Eigen yaml-cpp PRIVATE_DEPS mocca_common)
mocca_module(centroidal DEPS mocca_common mocca_contact mocca_robot PRIVATE_DEPS PkgConfig::IPOPT)
mocca_module(feedback DEPS mocca_centroidal mocca_contact PRIVATE_DEPS mocca_common)
mocca_module(motion DEPS mocca_centroidal mocca_common mocca_contact mocca_feedback mocca_robot)
mocca_module(wbc DEPS mocca_feedback mocca_motion mocca_qp mocca_robot
             PRIVATE_DEPS mocca_common mocca_contact)
mocca_module(sim DEPS mocca_contact mocca_robot PRIVATE_DEPS mocca_common)
mocca_module(scenario DEPS mocca_centroidal mocca_common mocca_contact mocca_feedback mocca_io
             mocca_motion mocca_robot mocca_sim mocca_wbc PRIVATE_DEPS mocca_video yaml-cpp OpenSSL::Crypto)
# The code's version (commit + a hash of the uncommitted diff), regenerated at every build: the
# sweep jobs' cache keys (src/scenario/code_version.cpp; docs/scenario.md "Sweeps as jobs").
set(MOCCA_GENERATED_DIR "${CMAKE_BINARY_DIR}/generated")
add_custom_target(mocca_code_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${MOCCA_SOURCE_DIR}
          -DOUT=${MOCCA_GENERATED_DIR}/mocca_code_version.hpp
          -P ${MOCCA_SOURCE_DIR}/cmake/code_version.cmake
  BYPRODUCTS ${MOCCA_GENERATED_DIR}/mocca_code_version.hpp
  COMMENT "" VERBATIM)
add_dependencies(mocca_scenario mocca_code_version)
target_include_directories(mocca_scenario PRIVATE ${MOCCA_GENERATED_DIR})
file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/apps/mocca/*.cpp")
add_executable(mocca ${app_srcs})
target_link_libraries(mocca PRIVATE mocca_centroidal mocca_common mocca_contact mocca_io mocca_qp mocca_qpfile mocca_robot mocca_scenario mocca_testing mocca_wbc CLI11::CLI11)
target_compile_definitions(mocca PRIVATE MOCCA_SOURCE_DIR="${MOCCA_SOURCE_DIR}" MOCCA_VERSION="${PROJECT_VERSION}")

if(MOCCA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # libpng (test only): the plot tests decode the PNGs they draw.
  find_package(PNG REQUIRED)
  include(GoogleTest)
  # One test executable per module: tests/NAME/*_test.cpp. Its tests carry the ctest label LABEL
  # (default unit; closed_loop for the scenario runs, which the sanitizer build does not run):
  # `ctest -L unit` runs the unit tests, and the target unit_tests builds their executables.
  add_custom_target(unit_tests)
  function(mocca_tests name)
    cmake_parse_arguments(T "" "LABEL" "DEPS" ${ARGN})
    if(NOT T_LABEL)
      set(T_LABEL unit)
    endif()
    file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/${name}/*.cpp")
    if(NOT srcs)
      return()
    endif()
    add_executable(test_${name} ${srcs})
    target_link_libraries(test_${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
    target_include_directories(test_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    target_compile_definitions(test_${name} PRIVATE MOCCA_SOURCE_DIR="${MOCCA_SOURCE_DIR}"
                               MOCCA_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${T_LABEL})
    if(T_LABEL STREQUAL "unit")
      add_dependencies(unit_tests test_${name})
    endif()
  endfunction()
  mocca_tests(common DEPS mocca_common)
  # The dependency check: CMake's link graph = the #include graph = DESIGN.md's layering.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME deps.check COMMAND Python3::Interpreter ${MOCCA_SOURCE_DIR}/scripts/check_deps.py
                                   --root ${MOCCA_SOURCE_DIR})
  set_tests_properties(deps.check PROPERTIES SKIP_RETURN_CODE 77 LABELS check)
  mocca_tests(qp DEPS mocca_qp mocca_qpfile mocca_testing mocca_io PkgConfig::IPOPT)
  # The allocation tests count malloc, calloc and realloc too (tests/support/alloc_counter.hpp):
  # Eigen's temporaries come from std::malloc, not operator new.
  set(alloc_wrap "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc")
  target_link_options(test_qp PRIVATE ${alloc_wrap})
  mocca_tests(robot DEPS mocca_robot mocca_sim)
  mocca_tests(contact DEPS mocca_contact)
  mocca_tests(centroidal DEPS mocca_centroidal mocca_contact PkgConfig::IPOPT)
  mocca_tests(motion DEPS mocca_motion)
  target_link_options(test_motion PRIVATE ${alloc_wrap})
  mocca_tests(io DEPS mocca_io mocca_common PNG::PNG)
  target_link_options(test_io PRIVATE ${alloc_wrap})
  mocca_tests(video DEPS mocca_video mocca_common)
  mocca_tests(qpfile DEPS mocca_qpfile mocca_testing mocca_common)
  mocca_tests(feedback DEPS mocca_feedback mocca_centroidal mocca_contact)
  target_link_options(test_feedback PRIVATE ${alloc_wrap})
  mocca_tests(wbc DEPS mocca_wbc mocca_sim)
  target_link_options(test_wbc PRIVATE ${alloc_wrap})
  mocca_tests(sim DEPS mocca_sim mocca_robot)
  target_link_options(test_sim PRIVATE ${alloc_wrap})
  mocca_tests(scenario DEPS mocca_scenario LABEL closed_loop)
  # The command-line tool, end to end (exit codes, outputs).
  file(GLOB cli_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/cli/*.sh")
  foreach(t ${cli_tests})
    get_filename_component(tname ${t} NAME_WE)
    add_test(NAME cli.${tname} COMMAND bash ${t} $<TARGET_FILE:mocca> ${MOCCA_SOURCE_DIR})
    # 77: the test cannot run here (e.g. the Slurm test without root or Slurm).
    set_tests_properties(cli.${tname} PROPERTIES SKIP_RETURN_CODE 77 LABELS cli)
  endforeach()
endif()

if(MOCCA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  # One benchmark executable per bench/NAME_bench.cpp.
  file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp")
  foreach(b ${bench_srcs})
    get_filename_component(bname ${b} NAME_WE)
    add_executable(${bname} ${b})
    target_link_libraries(${bname} PRIVATE mocca_motion mocca_feedback mocca_centroidal mocca_contact mocca_scenario mocca_sim mocca_io mocca_robot mocca_qp
                          mocca_testing mocca_video mocca_common benchmark::benchmark)
    target_compile_definitions(${bname} PRIVATE MOCCA_SOURCE_DIR="${MOCCA_SOURCE_DIR}")
  endforeach()
endif()
