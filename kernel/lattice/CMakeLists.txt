hexweb_kernel_area(lattice SOURCES lattice.cpp web.cpp footprint.cpp multilevel.cpp plane_fit.cpp)
