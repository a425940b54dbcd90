# The labs' reference meshes, made by the project's own exporters (the solutions' --export):
# lab 05's vase, lab 04's torus (48 sides x 96 rings, the lab's defaults, and 7 x 11) and lab
# 06's gluSphere(1, 32, 16) and (2.5, 7, 5): the sizes the grader tests. For the tests and benchmarks that need real meshes (the MikkTSpace
# comparison, bench/tangents.py), instead of reading the grader's data by a test's name.
#   cmake -DLAB04=lab04_solution -DLAB05=lab05_solution -DLAB06=lab06_solution -DOUT=DIR
#         -P ExportMeshes.cmake          writes DIR/vase.gltf, torus.gltf, sphere.gltf, ...
foreach(var LAB04 LAB05 LAB06 OUT)
  if(NOT ${var})
    message(FATAL_ERROR "ExportMeshes.cmake: -D${var}=... is required")
  endif()
endforeach()
file(MAKE_DIRECTORY ${OUT})
# export NAME EXE ARGS...: EXE --export OUT/NAME.gltf ARGS, written beside and renamed, so a
# reader never sees half a file.
function(export name exe)
  execute_process(COMMAND ${exe} --export ${OUT}/${name}.tmp.gltf ${ARGN} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${exe} --export ${name}.gltf ${ARGN} failed (${rc}): ${err}")
  endif()
  file(RENAME ${OUT}/${name}.tmp.gltf ${OUT}/${name}.gltf)
endfunction()
export(vase ${LAB05})
export(torus ${LAB04} --sides 48 --rings 96)
export(torus-7x11 ${LAB04} --sides 7 --rings 11)
export(sphere ${LAB06} --radius 1 --slices 32 --stacks 16)
export(sphere-2.5-7-5 ${LAB06} --radius 2.5 --slices 7 --stacks 5)
