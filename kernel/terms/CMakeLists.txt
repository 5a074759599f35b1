hexweb_kernel_area(terms SOURCES fairing.cpp planar.cpp proximity.cpp boundary.cpp geodesic.cpp
                   circular.cpp local_planar.cpp congruent.cpp
                   DEPS hexweb_solve hexweb_lattice hexweb_reference PRIVATE_DEPS TBB::tbb)
