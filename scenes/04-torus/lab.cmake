# Lab 04, the torus's tangents from differential geometry (cmake/AddLab.cmake).
add_lab(04-torus
  STUDENT torus.cpp torus.vert torus.frag
  SCENE scene.cpp
  TESTS lab04_test.cpp
  GL_TESTS lab04_gl_test.cpp
  PROBE probe.cpp)
