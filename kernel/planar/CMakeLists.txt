hexweb_kernel_area(planar
  SOURCES normal_plane_family.cpp planar_web_surface.cpp cor4_constraints.cpp plane_web.cpp
          triviality.cpp
  DEPS hexweb_lattice hexweb::deps::occt)
