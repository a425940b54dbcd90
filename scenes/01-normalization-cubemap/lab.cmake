# Lab 01, the normalization cube map: the student's files (labs/ and solutions/ of this name),
# the scene, the tests and the probe's cases, all in this folder (cmake/AddLab.cmake).
add_lab(01-normalization-cubemap
  STUDENT cubemap.cpp normalize.frag
  SCENE scene.cpp
  TESTS lab01_test.cpp
  GL_TESTS lab01_gl_test.cpp
  PROBE probe.cpp)
