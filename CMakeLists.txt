cmake_minimum_required(VERSION 3.22)
project(safefall VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(mujoco 2.2 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)  # trial persistence (server/session/trial_db.h)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

# Sanitizer builds (scripts/test --sanitize, each in its own build directory):
# -DSAFEFALL_SANITIZE=address,undefined or =thread; -DSAFEFALL_FUZZ=ON adds the libFuzzer
# harnesses (tests/fuzz, clang).
set(SAFEFALL_SANITIZE "" CACHE STRING "sanitizers for every target: address,undefined | thread")
option(SAFEFALL_FUZZ "build the libFuzzer harnesses (clang)" OFF)
if(SAFEFALL_SANITIZE)
  add_compile_options(-fsanitize=${SAFEFALL_SANITIZE} -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SAFEFALL_SANITIZE})
endif()
if(SAFEFALL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings as errors on our own code only (applied per target below).
set(SAFEFALL_WARNINGS -Wall -Wextra -Wpedantic -Werror)
# ccache, where installed, makes rebuilds and further checkouts cheap (no object file holds an
# absolute path of the checkout: see server/common/build_paths.h).
find_program(SAFEFALL_CCACHE ccache)
if(SAFEFALL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SAFEFALL_CCACHE}")
endif()
set(SAFEFALL_MODEL_DIR "${CMAKE_SOURCE_DIR}/models/nao")
set(SAFEFALL_WEB_DIR "${CMAKE_SOURCE_DIR}/web")

# safefall_library(<name> DIRS <dir>... LIBS <lib>...): a static library of every .cc in DIRS.
function(safefall_library name)
  cmake_parse_arguments(ARG "" "" "DIRS;LIBS" ${ARGN})
  set(srcs)
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB dir_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${dir}/*.cc")
    list(APPEND srcs ${dir_srcs})
  endforeach()
  if(NOT srcs)  # a layer whose sources have not landed yet
    set(srcs "${CMAKE_BINARY_DIR}/${name}_empty.cc")
    file(WRITE ${srcs} "")
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SAFEFALL_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_LIBS})
  target_compile_definitions(${name} PUBLIC SAFEFALL_VERSION="${PROJECT_VERSION}")
endfunction()

# Layers (docs/architecture.md *Layers*; tests/CMakeLists.txt `layering` checks the includes).
# controller/ never links Beast. The interface every backend and the solver share is header-only:
# controller/robot_interface.h, joint_speed_limits.h, profile.h, heading.h.
add_library(safefall_interface INTERFACE)
target_include_directories(safefall_interface INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(safefall_interface INTERFACE Eigen3::Eigen)
safefall_library(safefall_solver DIRS controller/solver
  LIBS safefall_interface mujoco::mujoco Eigen3::Eigen)
safefall_library(safefall_controller DIRS controller/estimation controller/fall
  LIBS safefall_solver)
# The per-tick numeric kernels (fixed-size Eigen: kinematics, Jacobians, IK, the fall predictor)
# gain from -O3's unrolling and vectorisation (docs/performance.md); the rest stays at the build
# type's level. Debug builds keep -O0.
foreach(lib safefall_solver safefall_controller)
  target_compile_options(${lib} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endforeach()
# The checkout's data paths, in one generated file (server/common/build_paths.h).
configure_file("${CMAKE_SOURCE_DIR}/server/common/build_paths.cc.in"
  "${CMAKE_BINARY_DIR}/generated/build_paths.cc" @ONLY)
add_library(safefall_paths STATIC "${CMAKE_BINARY_DIR}/generated/build_paths.cc")
target_include_directories(safefall_paths PUBLIC ${CMAKE_SOURCE_DIR})
# The backend seam: what the live session needs from any robot (server/backend/live_backend.h).
safefall_library(safefall_backend DIRS server/backend
  LIBS safefall_controller)
safefall_library(safefall_sim DIRS server/sim
  LIBS safefall_backend safefall_paths nlohmann_json::nlohmann_json Threads::Threads)
safefall_library(safefall_session DIRS server/session
  LIBS safefall_sim SQLite::SQLite3)
# The real-robot backend: link protocol, NaoRobot, the fake NAO (server/nao).
safefall_library(safefall_nao DIRS server/nao
  LIBS safefall_session)
safefall_library(safefall_api DIRS server/api
  LIBS safefall_session Boost::boost)
# The OpenAPI document (GET /api/v1/openapi.json) is kept once, as JSON; the build embeds it.
file(READ "${CMAKE_SOURCE_DIR}/server/api/openapi.json" SAFEFALL_OPENAPI_JSON)
configure_file("${CMAKE_SOURCE_DIR}/server/api/openapi.cc.in"
  "${CMAKE_BINARY_DIR}/generated/openapi.cc" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${CMAKE_SOURCE_DIR}/server/api/openapi.json")
target_sources(safefall_api PRIVATE "${CMAKE_BINARY_DIR}/generated/openapi.cc")

# The CLI subcommands as a library (tested directly), and the thin executable over them.
file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/server/app/*.cc")
list(REMOVE_ITEM app_srcs "${CMAKE_SOURCE_DIR}/server/app/main.cc")
add_library(safefall_app STATIC ${app_srcs})
target_include_directories(safefall_app PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(safefall_app PRIVATE ${SAFEFALL_WARNINGS})
target_link_libraries(safefall_app PUBLIC safefall_api safefall_nao)
add_executable(safefall server/app/main.cc)
target_compile_options(safefall PRIVATE ${SAFEFALL_WARNINGS})
target_link_libraries(safefall PRIVATE safefall_app)

enable_testing()
add_subdirectory(tests)
if(SAFEFALL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
