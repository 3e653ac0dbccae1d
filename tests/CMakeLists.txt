find_package(doctest REQUIRED)

# Unit tests of the core (no Gmsh).
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(core_tests ${UNIT_TESTS})
target_link_libraries(core_tests PRIVATE remesh6d_core doctest::doctest)
add_test(NAME core_tests COMMAND core_tests)

# Tests of the Gmsh-backed layer.
file(GLOB CAD_TESTS CONFIGURE_DEPENDS cad/*.cpp)
if(CAD_TESTS)
  add_executable(cad_tests ${CAD_TESTS})
  target_link_libraries(cad_tests PRIVATE remesh6d_cad doctest::doctest)
  target_compile_definitions(cad_tests PRIVATE
    REMESH6D_CAD_INPUTS="${PROJECT_SOURCE_DIR}/cad_inputs")
  add_test(NAME cad_tests COMMAND cad_tests)
endif()

# End-to-end runs of the binary.
file(GLOB E2E_SCRIPTS CONFIGURE_DEPENDS e2e/*.cmake)
foreach(script ${E2E_SCRIPTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME e2e_${name}
    COMMAND ${CMAKE_COMMAND} -DREMESH6D=$<TARGET_FILE:remesh6d>
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/e2e_${name}
      -P ${script})
  # CTest's default of 1500 s per test would cut the run of every model, which
  # guards each step against hangs itself (tests/e2e/cad_models.cmake).
  set_tests_properties(e2e_${name} PROPERTIES TIMEOUT 5400)
endforeach()
