hexweb_kernel_area(reference
  SOURCES bvh_detail.cpp triangle_mesh_index.cpp surface.cpp boundary_curve.cpp rigid_fit.cpp
          guided_sweep.cpp
  DEPS hexweb::deps::occt TBB::tbb)
