# Lab 03, tangent space on two planes (cmake/AddLab.cmake).
add_lab(03-two-planes
  STUDENT rotation.cpp planes.vert planes.frag
  SCENE scene.cpp
  TESTS lab03_test.cpp
  GL_TESTS lab03_gl_test.cpp
  PROBE probe.cpp)
