#include "kernel/solve/sparse_cholesky.h"

#include <cholmod.h>

#include <cstring>
#include <stdexcept>

// The OpenMP runtime CHOLMOD is built with, if any (weak: no link dependency of our own).
extern "C" {
int omp_get_max_active_levels(void) __attribute__((weak));
void omp_set_max_active_levels(int) __attribute__((weak));
}

namespace hexweb::solve {

namespace {

// CHOLMOD's supernodal factorization (SuiteSparse 5) opens OpenMP parallel regions, with a fixed
// thread count, for the small copies of every supernode. Their threads wait actively between
// regions and take the cores from the BLAS and from our own threads: on 2 cores a
// factorization took half again as long (Fig. 7/8's fine level, 30k variables: 0.46 s against
// 0.32 s; the row to the paper's figures 1.07 s against 0.80 s, measured). Within CHOLMOD's calls
// OpenMP regions are inactive (one thread, no team); the calling thread's setting is restored
// afterwards. Since GCC 11 libgomp keeps max-active-levels per thread (Debian 12: libgomp 12), so
// solves on TBB or Python worker threads do not race on it; with an older, process-wide one, two
// threads' save and restore could interleave.
class SerialOpenMp {
 public:
  SerialOpenMp() {
    if (omp_get_max_active_levels && omp_set_max_active_levels) {
      saved_ = omp_get_max_active_levels();
      omp_set_max_active_levels(0);
    }
  }
  ~SerialOpenMp() {
    if (saved_ >= 0) omp_set_max_active_levels(saved_);
  }
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

struct SparseCholesky::Impl {
  cholmod_common c;
  cholmod_factor* L = nullptr;
  explicit Impl(bool supernodal) {
    cholmod_start(&c);
    c.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_AUTO;
    c.final_asis = 1;
    c.quick_return_if_not_posdef = 1;
    c.print = 0;
  }
  ~Impl() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  // A view (no copy) of Eigen's compressed upper triangle.
  cholmod_sparse view(const Eigen::SparseMatrix<double>& A) const {
    cholmod_sparse s;
    std::memset(&s, 0, sizeof s);
    s.nrow = static_cast<size_t>(A.rows());
    s.ncol = static_cast<size_t>(A.cols());
    s.nzmax = static_cast<size_t>(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = 1;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
};

SparseCholesky::SparseCholesky(bool supernodal) : impl_(std::make_unique<Impl>(supernodal)) {}
SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::analyze(const Eigen::SparseMatrix<double>& upper) {
  if (!upper.isCompressed()) throw std::invalid_argument("SparseCholesky: matrix not compressed");
  if (impl_->L) cholmod_free_factor(&impl_->L, &impl_->c);
  cholmod_sparse A = impl_->view(upper);
  const SerialOpenMp serial;
  impl_->L = cholmod_analyze(&A, &impl_->c);
  return impl_->L != nullptr && impl_->c.status >= CHOLMOD_OK;
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& upper) {
  if (!impl_->L) return false;
  cholmod_sparse A = impl_->view(upper);
  const SerialOpenMp serial;
  cholmod_factorize(&A, impl_->L, &impl_->c);
  return impl_->c.status == CHOLMOD_OK && impl_->L->minor == impl_->L->n;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  cholmod_dense B;
  std::memset(&B, 0, sizeof B);
  B.nrow = B.d = static_cast<size_t>(b.size());
  B.ncol = 1;
  B.nzmax = B.nrow;
  B.x = const_cast<double*>(b.data());
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  const SerialOpenMp serial;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, impl_->L, &B, &impl_->c);
  Eigen::VectorXd x;
  if (X) {
    x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), b.size());
    cholmod_free_dense(&X, &impl_->c);
  }
  return x;
}

double SparseCholesky::factorNonZeros() const { return impl_->c.lnz; }
double SparseCholesky::flops() const { return impl_->c.fl; }

}  // namespace hexweb::solve
