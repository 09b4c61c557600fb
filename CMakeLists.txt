# grasp — learning how to approach an unknown object to grasp it (Balaguer & Carpin).
#
# Targets: grasp (libgrasp.so.1, the C ABI), tests, examples, benchmarks, Python bindings.
# Build through the top-level Makefile (`make build`, `make test`, `make demo`), or directly:
#   cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's PCL config needs it (its VTK/MPI targets) and for the C99
# header and dlopen tests.
project(grasp VERSION 0.1.0 LANGUAGES C CXX)

option(GRASP_BUILD_TESTS "Build the test suites" ON)
option(GRASP_BUILD_PYTHON "Build the pybind11 module" ON)
option(GRASP_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(GRASP_WERROR "Treat compiler warnings as errors" ON)
option(GRASP_BUILD_FUZZERS "Build the libFuzzer targets (clang only; tests/fuzz)" OFF)
# The physics judge (libgrasp_physics, MuJoCo): AUTO builds it when MuJoCo is found.
set(GRASP_BUILD_PHYSICS AUTO CACHE STRING "Build libgrasp_physics (MuJoCo): ON, OFF or AUTO")
# Robot-stack integrations, each AUTO (built when its Debian packages are found), ON or OFF:
# the arm_urdf driver (liburdfdom-dev), the ROS 1 node grasp_ros and the camera_rosbag driver
# (libroscpp-dev, libsensor-msgs-dev, libbz2-dev, liblz4-dev, ...).
set(GRASP_BUILD_URDF AUTO CACHE STRING "Build the arm_urdf driver (urdfdom): ON, OFF or AUTO")
set(GRASP_BUILD_ROS AUTO CACHE STRING "Build grasp_ros and camera_rosbag (ROS 1): ON, OFF or AUTO")
set(GRASP_SANITIZE "" CACHE STRING "Sanitizer build: address, thread, undefined, or empty")
set_property(CACHE GRASP_SANITIZE PROPERTY STRINGS "" address thread undefined)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Hidden by default: only GRASP_API symbols leave the library.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Debian's interpreter: it has numpy; the first python3 on PATH may not.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter")
endif()
if(NOT DEFINED PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "Python interpreter (pybind11)")
endif()

include(GNUInstallDirs)
include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# Where installed driver plugins live; the plugin host searches it last.
set(GRASP_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/grasp/plugins")
set(GRASP_PLUGIN_INSTALL_FULL_DIR "${CMAKE_INSTALL_PREFIX}/${GRASP_PLUGIN_INSTALL_DIR}")
# In the build tree every driver lands in one folder, so tests and tools find them by name.
set(GRASP_PLUGIN_BUILD_DIR "${PROJECT_BINARY_DIR}/plugins")

# grasp_find_optional(<option> <package> [args...]): find_package(<package> CONFIG [args...]) as
# the AUTO/ON/OFF option says: OFF skips it, ON requires it, AUTO takes it when found. A macro,
# so that <package>_FOUND is set in the caller's scope.
macro(grasp_find_optional option package)
  if(${option} STREQUAL "ON")
    find_package(${package} CONFIG REQUIRED ${ARGN})
  elseif(NOT ${option} STREQUAL "OFF")
    find_package(${package} CONFIG QUIET ${ARGN})
  endif()
endmacro()

# grasp_add_plugin(<target> SOURCES...): a driver shared object named grasp_<name>.so, built
# into GRASP_PLUGIN_BUILD_DIR and installed into GRASP_PLUGIN_INSTALL_DIR. Drivers never link
# libgrasp; only their entry symbols are exported.
function(grasp_add_plugin target)
  add_library(${target} MODULE ${ARGN})
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${target}
    LIBRARY_OUTPUT_DIRECTORY ${GRASP_PLUGIN_BUILD_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/plugins)
  grasp_plugin_link_options(${target})
  grasp_target_warnings(${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${GRASP_PLUGIN_INSTALL_DIR})
endfunction()

# Link options every driver (shipped, test or template) gets in this build: no undefined
# symbols, and only the entry symbols exported.
function(grasp_plugin_link_options target)
  target_link_options(${target} PRIVATE ${GRASP_NO_UNDEFINED}
    "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/plugin.map")
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/plugin.map)
endfunction()

# Before any add_subdirectory: tests registered in examples/ (dlopen_client, drivers_client)
# are only kept when testing is already enabled.
if(GRASP_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(src)
add_subdirectory(plugins)
add_subdirectory(tools)
add_subdirectory(examples)
# grasp_ros (ROS 1): built when Debian's roscpp, tf2_ros and message packages are found (the
# imported target PkgConfig::GRASP_ROS_DEPS is what ros/ links).
if(NOT GRASP_BUILD_ROS STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(GRASP_ROS_DEPS QUIET IMPORTED_TARGET roscpp tf2_ros sensor_msgs geometry_msgs
      visualization_msgs std_msgs)
  endif()
  if(GRASP_ROS_DEPS_FOUND AND EXISTS /usr/lib/gencpp/gen_cpp.py AND EXISTS /usr/lib/genpy/genmsg_py.py)
    add_subdirectory(ros)
    message(STATUS "grasp: the ROS 1 node grasp_ros is built (roscpp ${GRASP_ROS_DEPS_roscpp_VERSION})")
  elseif(GRASP_BUILD_ROS STREQUAL "ON")
    message(FATAL_ERROR "GRASP_BUILD_ROS=ON but ROS 1 was not found (scripts/install-deps installs it)")
  else()
    message(STATUS "grasp: ROS 1 not found: no grasp_ros node")
  endif()
endif()
if(GRASP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GRASP_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(GRASP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GRASP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# ---- install and package export -------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS grasp EXPORT graspTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/grasp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT graspTargets NAMESPACE grasp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grasp)
configure_package_config_file(cmake/graspConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/graspConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grasp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/graspConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/grasp)
# Relocatable: the prefix is found from the .pc file's own location.
file(RELATIVE_PATH GRASP_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(cmake/grasp.pc.in ${CMAKE_CURRENT_BINARY_DIR}/grasp.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/grasp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
