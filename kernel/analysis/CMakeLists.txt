# analysis links planar for the Fig. 4 triviality test (kernel/planar/triviality.h); planar never
# includes analysis, so there is no cycle.
hexweb_kernel_area(analysis SOURCES quality.cpp dof.cpp
                   DEPS hexweb_lattice hexweb_reference hexweb_planar PRIVATE_DEPS TBB::tbb)
