# Lab 06, the gluSphere assignment (cmake/AddLab.cmake).
# lab06_glu_test.cpp records libGLU's gluSphere by defining glVertex3f and the like in the test
# executable (-rdynamic): symbol interposition of Linux's shared libraries. Windows' GLU32.dll and
# macOS's framework bind to their own GL, so there lab 06 has its other tests only.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(lab06_glu lab06_glu_test.cpp TEST_LINK GLU)
else()
  set(lab06_glu "")
endif()
add_lab(06-glusphere
  STUDENT sphere.cpp
  SCENE scene.cpp
  TESTS lab06_test.cpp ${lab06_glu}
  GL_TESTS lab06_gl_test.cpp
  USES 05
  PROBE probe.cpp)
