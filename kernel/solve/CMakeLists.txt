hexweb_kernel_area(solve SOURCES problem.cpp levenberg_marquardt.cpp sparse_cholesky.cpp
                   symmetric_product.cpp
                   DEPS TBB::tbb hexweb::deps::cholmod)
