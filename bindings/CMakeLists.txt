# grasp._grasp: the pybind11 module over the C++ core (the same objects the C ABI wraps).
# Linked against the static grasp_core, so the module carries no dependency on libgrasp.so.
# The module and the package's .py files are assembled in ${PROJECT_BINARY_DIR}/python/grasp,
# so `PYTHONPATH=build/python` gives a working `import grasp` from the build tree; setup.py
# copies the built module from there into a wheel.
find_package(pybind11 2.10 CONFIG REQUIRED)

# NO_EXTRAS: no LTO (its serial link would cost a minute on two cores for little gain here).
pybind11_add_module(_grasp NO_EXTRAS
  module.cpp
  bind_errors.cpp
  bind_frame.cpp
  bind_options.cpp
  bind_camera.cpp
  bind_dataset.cpp
  bind_plugins.cpp
  bind_context.cpp
)
target_link_libraries(_grasp PRIVATE grasp_plugins grasp_core)
# The simulator's bindings (grasp.sim) when the build has the simulator.
if(TARGET grasp_sim)
  target_sources(_grasp PRIVATE bind_sim.cpp bind_eval.cpp)
  target_link_libraries(_grasp PRIVATE grasp_eval grasp_sim)
  target_compile_definitions(_grasp PRIVATE GRASP_PY_WITH_SIM)
  # grasp.sim.PhysicsJudge when the build has the physics judge (MuJoCo).
  if(TARGET grasp_physics_core)
    target_sources(_grasp PRIVATE bind_physics.cpp)
    target_link_libraries(_grasp PRIVATE grasp_physics_core)
    target_compile_definitions(_grasp PRIVATE GRASP_PY_WITH_PHYSICS)
  endif()
endif()
target_compile_definitions(_grasp PRIVATE GRASP_VERSION_STRING="${PROJECT_VERSION}")
grasp_target_warnings(_grasp)

set(GRASP_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/grasp)
set_target_properties(_grasp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRASP_PYTHON_DIR})

# The pure-Python part of the package, copied beside the module.
file(GLOB GRASP_PY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/grasp/*.py)
set(_copied)
foreach(src ${GRASP_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${GRASP_PYTHON_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${GRASP_PYTHON_DIR}/${name}
    DEPENDS ${src} COMMENT "Python package: ${name}" VERBATIM)
  list(APPEND _copied ${GRASP_PYTHON_DIR}/${name})
endforeach()
add_custom_target(grasp_python_files ALL DEPENDS ${_copied})
add_dependencies(_grasp grasp_python_files)
