# Lab 02, bump mapping a brick wall (cmake/AddLab.cmake).
add_lab(02-brick-wall
  STUDENT bricks.cpp wall.vert wall.frag
  SCENE scene.cpp
  TESTS lab02_test.cpp
  GL_TESTS lab02_gl_test.cpp
  PROBE probe.cpp)
