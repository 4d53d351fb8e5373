# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors

# The mipkit Python package's native part, mipkit._core (nanobind). pip install .
# (scikit-build-core, pyproject.toml) builds it with MIP_BUILD_PYTHON=ON and
# installs the "python" component: the extension and the OpenImageIO module
# beside it, where libmip looks for that first.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_DIR RESULT_VARIABLE found)
  if(NOT found EQUAL 0)
    message(FATAL_ERROR "MIP_BUILD_PYTHON needs nanobind for ${Python_EXECUTABLE} (pip install nanobind)")
  endif()
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_core NB_STATIC src/module.cpp src/options.cpp src/arrays.cpp src/progress.cpp)
target_link_libraries(_core PRIVATE mip mip_warnings)
# nanobind's own headers do not pass every warning libmip is held to.
target_compile_options(_core PRIVATE -Wno-shadow -Wno-conversion -Wno-pedantic)

install(TARGETS _core LIBRARY DESTINATION mipkit COMPONENT python)
install(TARGETS mip_oiio LIBRARY DESTINATION mipkit COMPONENT python)
