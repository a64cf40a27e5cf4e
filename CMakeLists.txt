cmake_minimum_required(VERSION 3.18)
project(legible VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Hidden visibility for the core and the module: _core.so exports only PyInit__core, so the
# libraries it loads (libompl, KDL) never bind to our copies of Eigen's template code.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
# `make test-asan`: AddressSanitizer + UndefinedBehaviorSanitizer build (in build-asan/).
option(LEGIBLE_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
if(LEGIBLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# `make test-tsan`: ThreadSanitizer build (in build-tsan/) of the core and the concurrent gtests.
option(LEGIBLE_SANITIZE_THREAD "Build everything with -fsanitize=thread" OFF)
if(LEGIBLE_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The wheel build (scikit-build-core sets SKBUILD) compiles only the library and the module.
if(SKBUILD)
  set(_legible_dev_default OFF)
else()
  set(_legible_dev_default ON)
endif()
option(LEGIBLE_BUILD_TESTS "Build the GoogleTest suites" ${_legible_dev_default})
option(LEGIBLE_BUILD_BENCHMARKS "Build the C++ micro-benchmarks" ${_legible_dev_default})
option(LEGIBLE_BUILD_PYTHON "Build the pybind11 module legible._core" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
# TinyXML parses SRDF files (cpp/src/robot/srdf.cpp); urdfdom depends on it already.
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)

# ---------------------------------------------------------------- core library
file(GLOB_RECURSE LEGIBLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(legible STATIC ${LEGIBLE_SOURCES})
add_library(legible::legible ALIAS legible)
target_include_directories(legible PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include
                                          ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(legible SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
# libompl before liborocos-kdl: both export instantiations of Eigen templates, and the dynamic
# linker binds every library's calls to the first definition in load order. KDL's copies crash
# inside OMPL's informed samplers (ProlateHyperspheroid), so OMPL must come first.
target_link_libraries(legible PUBLIC Eigen3::Eigen fcl urdfdom::urdfdom_model
                                     ${OMPL_LIBRARIES} ${orocos_kdl_LIBRARIES} Threads::Threads)
target_compile_options(legible PRIVATE -Wall -Wextra)
target_include_directories(legible SYSTEM PRIVATE ${TINYXML_INCLUDE_DIR})
target_link_libraries(legible PRIVATE ${TINYXML_LIBRARY})

# The built-in WAM URDF lives once, in the Python package; C++ gets it embedded as a string.
set(LEGIBLE_WAM_URDF ${CMAKE_CURRENT_SOURCE_DIR}/python/legible/data/wam7.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LEGIBLE_WAM_URDF})
if(EXISTS ${LEGIBLE_WAM_URDF})
  file(READ ${LEGIBLE_WAM_URDF} LEGIBLE_WAM_URDF_TEXT)
else()
  set(LEGIBLE_WAM_URDF_TEXT "")
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/embedded_wam7_urdf.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/legible/embedded_wam7_urdf.hpp @ONLY)

# ---------------------------------------------------------------- python module
if(LEGIBLE_BUILD_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB LEGIBLE_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
  pybind11_add_module(_core ${LEGIBLE_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE legible)
  # Template instantiations from headers with default visibility (libstdc++, FCL) stay local
  # too: the module's dynamic symbol table holds PyInit__core only.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/core_exports.map "{ global: PyInit__core; local: *; };\n")
  target_link_options(_core PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_BINARY_DIR}/core_exports.map")
  target_compile_options(_core PRIVATE -Wall -Wextra)
  install(TARGETS _core LIBRARY DESTINATION legible)
  if(NOT SKBUILD)
    # Developer build: the module lands in <build>/python/legible/, which the package's
    # __init__ joins to its __path__ (pkgutil.extend_path) when <build>/python is on sys.path.
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python/legible)
  endif()
  # Type stubs (PEP 561): pybind11-stubgen describes the freshly linked module in
  # <build>/stubs/legible/_core.pyi, installed with py.typed next to the module, so a wheel is
  # typed. Loading the module needs numpy, and without scipy the stubs would name
  # scipy.sparse unimported; all three come with the wheel's build requirements.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pybind11_stubgen, numpy, scipy.sparse"
                  RESULT_VARIABLE LEGIBLE_STUBGEN_MISSING OUTPUT_QUIET ERROR_QUIET)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/python/legible/py.typed DESTINATION legible)
  if(LEGIBLE_SANITIZE OR LEGIBLE_SANITIZE_THREAD)
    # A sanitizer build's module loads only with its runtime preloaded into the interpreter
    # (make test-asan does that for pytest); the stubs come from the ordinary build.
    message(STATUS "sanitizer build: no type stubs for legible._core")
  elseif(LEGIBLE_STUBGEN_MISSING EQUAL 0)
    set(LEGIBLE_STUB ${CMAKE_CURRENT_BINARY_DIR}/stubs/legible/_core.pyi)
    add_custom_command(OUTPUT ${LEGIBLE_STUB}
      COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_stubs.py
              $<TARGET_FILE:_core> ${CMAKE_CURRENT_BINARY_DIR}/stubs
      DEPENDS _core ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_stubs.py
      COMMENT "Type stubs of legible._core (pybind11-stubgen)" VERBATIM)
    add_custom_target(legible_stubs ALL DEPENDS ${LEGIBLE_STUB})
    install(FILES ${LEGIBLE_STUB} DESTINATION legible)
  else()
    message(WARNING "pybind11-stubgen, numpy or scipy is not importable by ${Python_EXECUTABLE}: "
                   "legible._core gets no type stubs (pip install pybind11-stubgen numpy scipy)")
  endif()
endif()

# ---------------------------------------------------------------- tests and benchmarks
if(LEGIBLE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB LEGIBLE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/tests/test_*.cpp)
  foreach(src ${LEGIBLE_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE legible GTest::gtest GTest::gtest_main)
    target_compile_options(${name} PRIVATE -Wall -Wextra)
    target_compile_definitions(${name} PRIVATE
      LEGIBLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cpp/tests/data")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endforeach()
endif()

if(LEGIBLE_BUILD_BENCHMARKS)
  file(GLOB LEGIBLE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bench/bench_*.cpp)
  foreach(src ${LEGIBLE_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE legible)
    target_compile_options(${name} PRIVATE -Wall -Wextra)
  endforeach()
endif()
