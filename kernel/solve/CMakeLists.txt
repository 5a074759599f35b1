hexweb_kernel_area(solve SOURCES problem.cpp levenberg_marquardt.cpp sparse_cholesky.cpp
                   DEPS TBB::tbb hexweb::deps::cholmod)
