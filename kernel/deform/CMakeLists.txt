hexweb_kernel_area(deform
  SOURCES deformation.cpp
  DEPS hexweb_planar
  PRIVATE_DEPS hexweb::deps::nlopt)
