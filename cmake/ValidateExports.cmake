# The reference's exports against the Khronos glTF validator: lab 04's torus (default and
# another M, N, sides, rings), lab 06's sphere (the handout's gluSphere(1.5, 16, 8), GLU's
# smallest valid one and its largest, 239 x 239), lab 05's vase, and `tangents_solution` and
# lab 05's --mesh on the Khronos models where ../shared/assets/gltf has them; the vase, the
# torus, a sphere and the Khronos models with MikkTSpace's tangents too (--method mikktspace,
# with -DMIKKTSPACE=ON: where the framework has framework/mikktspace.cpp). Zero errors are
# required. Prints "bumplab-skip: ..." (the test's SKIP_REGULAR_EXPRESSION) when node or the
# validator (tools/gltf-validator/node_modules, installed by ./bumplab) is missing.
# Usage: cmake -DLAB=lab05 -DTORUS=lab04 -DSPHERE=lab06 -DTANGENTS=... -DVALIDATOR=...
#        -DASSETS=... -DOUT=... [-DMIKKTSPACE=ON] -P ValidateExports.cmake
find_program(NODE node)
if(NOT NODE)
  message("bumplab-skip: node is not installed, so the glTF validator cannot run (apt-get install nodejs npm, then ./bumplab build)")
  return()
endif()
if(NOT EXISTS ${VALIDATOR}/node_modules/gltf-validator)
  message("bumplab-skip: the glTF validator is not installed in tools/gltf-validator/node_modules (./bumplab build installs it with npm ci)")
  return()
endif()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(files "")
execute_process(COMMAND ${LAB} --export ${OUT}/vase.gltf RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${LAB} --export failed (${rc}): ${err}")
endif()
list(APPEND files ${OUT}/vase.gltf)
# export NAME EXE ARGS...: EXE --export OUT/NAME.gltf ARGS, added to the files to validate.
function(export name exe)
  execute_process(COMMAND ${exe} --export ${OUT}/${name}.gltf ${ARGN} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${exe} --export ${name}.gltf ${ARGN} failed (${rc}): ${err}")
  endif()
  set(files ${files} ${OUT}/${name}.gltf PARENT_SCOPE)
endfunction()
export(torus ${TORUS})
export(torus-5-1.5-5-7 ${TORUS} --M 5 --N 1.5 --sides 5 --rings 7)
export(sphere-1.5-16-8 ${SPHERE} --radius 1.5 --slices 16 --stacks 8)
export(sphere-1-2-2 ${SPHERE} --radius 1 --slices 2 --stacks 2)
export(sphere-1-239-239 ${SPHERE} --radius 1 --slices 239 --stacks 239)
# The labs' meshes with MikkTSpace's tangents in place of their own (--export --method mikktspace).
if(MIKKTSPACE)
  export(vase-mikktspace ${LAB} --method mikktspace)
  export(torus-mikktspace ${TORUS} --method mikktspace)
  export(sphere-1.5-16-8-mikktspace ${SPHERE} --radius 1.5 --slices 16 --stacks 8 --method mikktspace)
endif()
foreach(model NormalTangentTest NormalTangentMirrorTest)
  set(in ${ASSETS}/${model}/${model}.gltf)
  if(NOT EXISTS ${in})
    message(STATUS "${in} is absent: not validated")
    continue()
  endif()
  execute_process(COMMAND ${TANGENTS} ${in} --out ${OUT}/${model}.gltf RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${TANGENTS} ${in} failed (${rc}): ${err}")
  endif()
  list(APPEND files ${OUT}/${model}.gltf)
  # MikkTSpace's tangents (--method mikktspace: vertices split at mirror seams).
  if(MIKKTSPACE)
    execute_process(COMMAND ${TANGENTS} ${in} --out ${OUT}/${model}_mikktspace.gltf --method mikktspace
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${TANGENTS} ${in} --method mikktspace failed (${rc}): ${err}")
    endif()
    list(APPEND files ${OUT}/${model}_mikktspace.gltf)
  endif()
  # The same through --mesh: the lab executable's export of a loaded file.
  execute_process(COMMAND ${LAB} --mesh ${in} --export ${OUT}/${model}_lab.gltf RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${LAB} --mesh ${in} --export failed (${rc}): ${err}")
  endif()
  list(APPEND files ${OUT}/${model}_lab.gltf)
endforeach()
execute_process(COMMAND ${NODE} ${VALIDATOR}/validate.js ${files} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the glTF validator reports errors (status ${rc})")
endif()
