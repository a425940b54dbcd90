# Tests of whole lab executables, for every lab added with add_lab():
#  - "<lab> render is deterministic": two runs, with 1 and 2 llvmpipe threads, give the same bytes;
#  - "<lab> window matches offscreen": the first frame of a GLFW window under xvfb-run is the
#    offscreen render, pixel for pixel (same Mesa: REFERENCES.md measured them identical);
#  - "window input: keys, drag, scroll, resize, Esc" (lab 04 only: its scene does not move by
#    itself, so the window's last frame can be rendered again offscreen):
#    framework/window_input_test.py sends real X input with xdotool (skips without it).
# They run the reference where solutions/ exists, else the student's code.
get_property(labs GLOBAL PROPERTY BUMPLAB_LABS)
foreach(folder ${labs})
  string(SUBSTRING ${folder} 0 2 nn)
  if(TARGET lab${nn}_solution)
    set(exe lab${nn}_solution)
  else()
    set(exe lab${nn})
  endif()
  set(work ${CMAKE_BINARY_DIR}/system-tests/${folder})
  add_test(NAME "lab${nn} render is deterministic"
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> -DWORK=${work}/determinism
            -P ${CMAKE_SOURCE_DIR}/cmake/RenderTwice.cmake)
  set_tests_properties("lab${nn} render is deterministic" PROPERTIES LABELS gl)
  if(XVFB_RUN)
    add_test(NAME "lab${nn} window matches offscreen"
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> -DWORK=${work}/window
              -DXVFB_RUN=${XVFB_RUN} -P ${CMAKE_SOURCE_DIR}/cmake/WindowTest.cmake)
    # Xvfb servers are cheap but each takes a display number: one at a time.
    set_tests_properties("lab${nn} window matches offscreen" PROPERTIES RESOURCE_LOCK xvfb LABELS gl)
    if(nn STREQUAL "04")
      find_package(Python3 COMPONENTS Interpreter REQUIRED)
      add_test(NAME "window input: keys, drag, scroll, resize, Esc"
        COMMAND ${XVFB_RUN} -a -s "-screen 0 640x480x24"
                ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/framework/window_input_test.py
                --exe $<TARGET_FILE:${exe}> --toggle bump --key b --work ${work}/input)
      set_tests_properties("window input: keys, drag, scroll, resize, Esc" PROPERTIES
        RESOURCE_LOCK xvfb SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS gl)
    endif()
  endif()
endforeach()
