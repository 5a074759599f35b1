hexweb_kernel_area(deform
  SOURCES deformation.cpp dual_qp.cpp
  DEPS hexweb_planar
  PRIVATE_DEPS hexweb::deps::nlopt)
