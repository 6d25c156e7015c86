# The Python package axzb: python/axzb/*.py over the compiled _axzb
# (python/src), laid out in ${PROJECT_BINARY_DIR}/python/axzb so that
# PYTHONPATH=build/python /usr/bin/python3 -c "import axzb" works, and
# installed by `cmake --install build --component python --prefix P` into
# P/${AXZB_PYTHON_INSTALL_DIR} (a venv's site-packages with P = the venv).
file(GLOB AXZB_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# No link-time optimisation of the bindings (pybind11_add_module adds -flto
# unless CMAKE_INTERPROCEDURAL_OPTIMIZATION is set): the work is in the
# libraries, and LTO compiles these files a second time at link.
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()
pybind11_add_module(_axzb MODULE ${AXZB_PYTHON_SOURCES})
target_link_libraries(_axzb PRIVATE axzb axzb_simulation axzb_images axzb_app)
axzb_unity_sources(_axzb)
set(AXZB_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/axzb)
set_target_properties(_axzb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${AXZB_PYTHON_PACKAGE_DIR})

set(AXZB_PYTHON_FILES __init__.py __init__.pyi _axzb.pyi py.typed)
foreach(file ${AXZB_PYTHON_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/axzb/${file} ${AXZB_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

set(AXZB_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install --component python` puts the package, relative to the prefix")
install(TARGETS _axzb LIBRARY DESTINATION ${AXZB_PYTHON_INSTALL_DIR}/axzb COMPONENT python)
list(TRANSFORM AXZB_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/axzb/)
install(FILES ${AXZB_PYTHON_FILES} DESTINATION ${AXZB_PYTHON_INSTALL_DIR}/axzb COMPONENT python)

if(AXZB_BUILD_TESTS)
  # The pytest suite (python/tests), against the CLI and OpenCV's cv2.
  add_test(NAME Python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AXZB_CLI=$<TARGET_FILE:axzb_cli>;AXZB_SHARED_DATA_DIR=${AXZB_SHARED_DATA_DIR};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
  # The documented install routes, each in a fresh venv: cmake --install,
  # and pip over pyproject.toml (AXZB_BUILD_DIR: setup.py reuses this build, not its own build-pip).
  foreach(route cmake pip)
    set(name Python.InstallRoute)
    if(route STREQUAL "pip")
      set(name Python.PipInstall)
    endif()
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} -DROUTE=${route} -DBUILD_DIR=${PROJECT_BINARY_DIR}
              -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPYTHON=${Python_EXECUTABLE}
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_${route}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_route_test.cmake)
    set_tests_properties(${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "AXZB_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
  # Both build the extension target of this folder (pip) or read it: never at once.
  set_tests_properties(Python.InstallRoute Python.PipInstall PROPERTIES RESOURCE_LOCK axzb_python_package)
endif()
