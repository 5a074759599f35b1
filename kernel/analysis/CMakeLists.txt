hexweb_kernel_area(analysis SOURCES quality.cpp dof.cpp
                   DEPS hexweb_lattice hexweb_reference PRIVATE_DEPS TBB::tbb)
