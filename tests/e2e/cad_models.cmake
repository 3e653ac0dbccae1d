# The CAD path of remesh6d on every model of cad_inputs/: exit status 0 (1 is
# accepted, with a warning, only for the models listed in `degraded`: a mesh was
# written but some patch is below the quality asked; docs/cad_models.md says which
# patches and why), the output opens in Gmsh without errors and carries the
# "min 6D angle" view, no temporary file is left, 1 and 2 threads give the same
# bytes, and --volume puts tetrahedra in every volume.
# Run by CTest with -DREMESH6D=... -DSOURCE_DIR=... -DWORK_DIR=...
cmake_minimum_required(VERSION 3.18)

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
find_program(GMSH gmsh)
if(NOT GMSH)  # the Debian package gmsh (scripts/install-deps.sh): opening the output is a check
  message(FATAL_ERROR "the gmsh program is not installed: cannot check that Gmsh opens the output")
endif()

set(models
  filleted_box.brep cylinder_small_fillet.brep torus.brep bspline_patch.brep
  cube_cylinder.step sphere_rhino.igs cone.brep cyl_seam_loop.brep torus.stp screw.step
  as1_tu_203.stp block.stp capot.brep crankarm.brep fridge_opened.brep hammer.iges
  m6_screw.step mambo_s34.step pump_carter.stp t20_data.step)
# Below the quality asked at this size (measured at --relative-size 0.05 with the
# commit that added them here; the open gaps of docs/cad_models.md): small strongly
# curved fillets, cusps, faces narrower than L / 8, and a few patches with one to
# three bad triangles.
set(degraded block.stp capot.brep crankarm.brep fridge_opened.brep hammer.iges m6_screw.step
  mambo_s34.step t20_data.step)
# --volume fails at this size (measured). On fridge_opened the hinge plates
# touch the body face to face without being glued, and Gmsh's own volume mesh
# fails there too (overlapping facets). block.stp meshes since the fold retry
# guards only where triangles crossed (278,274 tetrahedra; Gmsh's boundary
# recovery failed on the coarser fillets of the whole-patch guard).
set(volumeFails fridge_opened.brep)
set(failures 0)

foreach(model ${models})
  get_filename_component(stem "${model}" NAME_WE)
  set(out "${WORK_DIR}/${stem}.msh")
  execute_process(COMMAND "${REMESH6D}" "${SOURCE_DIR}/cad_inputs/${model}" -o "${out}"
      --relative-size 0.05 -v 0
    RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr TIMEOUT 300)
  set(problems "")
  list(FIND degraded "${model}" known)
  if(rc STREQUAL "1" AND known GREATER -1)
    message(WARNING "${model}: exit 1 (quality not reached on some patch): ${stderr}")
  elseif(NOT rc STREQUAL "0")
    list(APPEND problems "exit status '${rc}'")
  endif()
  if(NOT EXISTS "${out}")
    list(APPEND problems "no output")
  else()
    file(READ "${out}" head LIMIT 64)
    if(NOT head MATCHES "^\\$MeshFormat\n4\\.1 0 8")
      list(APPEND problems "not an ASCII MSH 4.1 file")
    endif()
    file(STRINGS "${out}" view REGEX "^\"min 6D angle\"$")
    if(NOT view)
      list(APPEND problems "no \"min 6D angle\" view")
    endif()
    execute_process(COMMAND "${GMSH}" "${out}" -check RESULT_VARIABLE grc
      OUTPUT_VARIABLE gout ERROR_VARIABLE gerr TIMEOUT 120)
    # Duplicate nodes and elements where the input itself has coincident
    # entities that it does not share (as1_tu_203's assembly, fridge_opened's
    # touching parts): Gmsh's own mesh of the model has them too, and only then
    # are ours accepted. Any other error fails.
    string(REGEX REPLACE "Error[^\n]*duplicate[^\n]*" "" otherErrors "${gerr}")
    set(accepted FALSE)
    if(NOT otherErrors STREQUAL gerr)
      execute_process(COMMAND "${GMSH}" "${SOURCE_DIR}/cad_inputs/${model}" -2
          -o "${WORK_DIR}/${stem}_gmsh.msh" RESULT_VARIABLE orc OUTPUT_QUIET ERROR_QUIET
          TIMEOUT 300)
      execute_process(COMMAND "${GMSH}" "${WORK_DIR}/${stem}_gmsh.msh" -check
          OUTPUT_QUIET ERROR_VARIABLE ownErr TIMEOUT 120)
      if(orc EQUAL 0 AND ownErr MATCHES "Error[^\n]*duplicate")
        message(STATUS "${model}: duplicate nodes or elements, as in Gmsh's own mesh of it")
        set(accepted TRUE)  # gmsh -check then exits 1
      else()
        set(otherErrors "${gerr}")
      endif()
    endif()
    if(otherErrors MATCHES "Error" OR (NOT grc EQUAL 0 AND NOT accepted))
      list(APPEND problems "gmsh -check: ${gerr}")
    endif()
  endif()
  # Same bytes on one thread as on two.
  execute_process(COMMAND "${REMESH6D}" "${SOURCE_DIR}/cad_inputs/${model}"
      -o "${WORK_DIR}/${stem}_1.msh" --relative-size 0.05 --threads 1 -v 0 TIMEOUT 300)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${out}" "${WORK_DIR}/${stem}_1.msh"
    RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    list(APPEND problems "1 and 2 threads give different files")
  endif()
  # --volume: a tetrahedron block (MSH element type 4) on every volume of the model.
  file(STRINGS "${out}" counts LIMIT_COUNT 1 REGEX "^[0-9]+ [0-9]+ [0-9]+ [0-9]+$")
  string(REGEX REPLACE "^.* ([0-9]+)$" "\\1" volumes "${counts}")
  list(FIND volumeFails "${model}" knownVolume)
  # A guard against hangs, not a speed check (speed is measured by
  # scripts/cad_benchmark.py): Gmsh's 3D Delaunay refinement is slow on strongly
  # anisotropic surface meshes (measured: m6_screw.step 97-121 s, our 34k
  # triangles at s = 1; 0.6 s at s = 0), so a slower machine must not fail it.
  set(volumeTimeout 900)
  if(knownVolume GREATER -1)
    set(volumeTimeout 30)  # a known hang need not cost minutes of every run
  endif()
  execute_process(COMMAND "${REMESH6D}" "${SOURCE_DIR}/cad_inputs/${model}"
      -o "${WORK_DIR}/${stem}_vol.msh" --relative-size 0.05 --volume -v 0
    RESULT_VARIABLE vrc ERROR_VARIABLE verr TIMEOUT ${volumeTimeout})
  set(tetBlocks "")
  if(EXISTS "${WORK_DIR}/${stem}_vol.msh")
    file(STRINGS "${WORK_DIR}/${stem}_vol.msh" tetBlocks REGEX "^3 [0-9]+ 4 [0-9]+$")
    # The $Entities header of a model with 3 points and 4 surfaces looks like one.
    if(tetBlocks)
      list(GET tetBlocks 0 first)
      if(first STREQUAL counts)
        list(REMOVE_AT tetBlocks 0)
      endif()
    endif()
  endif()
  list(LENGTH tetBlocks tetVolumes)
  if(knownVolume GREATER -1 AND (vrc STREQUAL "2" OR vrc MATCHES "timeout"))
    message(WARNING "${model}: --volume failed (known): ${verr}")
  elseif(NOT (vrc STREQUAL "0" OR vrc STREQUAL "1") OR NOT tetVolumes EQUAL volumes)
    list(APPEND problems "--volume: exit '${vrc}', ${tetVolumes} of ${volumes} volumes meshed ${verr}")
  endif()
  file(GLOB partial "${WORK_DIR}/.*part*")
  if(partial)
    list(APPEND problems "temporary file left behind")
  endif()
  if(problems)
    message(SEND_ERROR "${model}: ${problems}\n  stderr: ${stderr}")
    math(EXPR failures "${failures} + 1")
  else()
    message(STATUS "${model}: ok")
  endif()
endforeach()

if(failures GREATER 0)
  message(FATAL_ERROR "${failures} model check(s) failed")
endif()
