# The labs: every folder NN-topic here with a lab.cmake (its add_lab call and whatever else that
# lab builds), in the order of their numbers, so a lab that USES another comes after it. Nothing
# else in the build names a lab: the grader's configuration, the corpus and the probes come from
# what add_lab records (cmake/AddLab.cmake).
file(GLOB lab_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]-*/lab.cmake)
list(SORT lab_files)
foreach(lab_file ${lab_files})
  include(${CMAKE_CURRENT_SOURCE_DIR}/${lab_file})
endforeach()

# The labs' meshes as the solutions export them (cmake/ExportMeshes.cmake), for the tests that
# compare tangent generators on real meshes (framework/mikktspace_test.cpp,
# tangents/tangents_test.cpp): the fixture lab_meshes.
if(TARGET lab04_solution AND TARGET lab05_solution AND TARGET lab06_solution)
  add_test(NAME "solutions: the labs' meshes, exported for the tangent comparisons"
    COMMAND ${CMAKE_COMMAND} -DLAB04=$<TARGET_FILE:lab04_solution> -DLAB05=$<TARGET_FILE:lab05_solution>
            -DLAB06=$<TARGET_FILE:lab06_solution> -DOUT=${CMAKE_BINARY_DIR}/lab_meshes
            -P ${CMAKE_SOURCE_DIR}/cmake/ExportMeshes.cmake)
  set_tests_properties("solutions: the labs' meshes, exported for the tangent comparisons"
    PROPERTIES FIXTURES_SETUP lab_meshes)
endif()
