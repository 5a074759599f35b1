#include "kernel/solve/problem.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace hexweb::solve {

Problem::Problem(const Eigen::MatrixX3d& V) : numVertices_(static_cast<int>(V.rows())) {
  x_.resize(3 * V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) x_.segment<3>(3 * v) = V.row(v).transpose();
}

int Problem::addVariables(const std::vector<double>& initial) {
  const int first = numVariables();
  x_.conservativeResize(first + static_cast<Eigen::Index>(initial.size()));
  for (size_t k = 0; k < initial.size(); ++k) x_[first + static_cast<Eigen::Index>(k)] = initial[k];
  if (!initial.empty()) auxBlocks_.emplace_back(first, static_cast<int>(initial.size()));
  return first;
}

Term& Problem::addTerm(std::unique_ptr<Term> term) {
  terms_.push_back(std::move(term));
  return *terms_.back();
}

Eigen::MatrixX3d Problem::positions() const {
  Eigen::MatrixX3d V(numVertices_, 3);
  for (int v = 0; v < numVertices_; ++v) V.row(v) = x_.segment<3>(3 * v).transpose();
  return V;
}

std::vector<double> Problem::termEnergies(const Eigen::VectorXd& x) const {
  std::vector<double> e;
  for (const auto& t : terms_) {
    // Deterministic: the same sum whatever the thread count, so runs are reproducible.
    const double sum = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<int>(0, t->numBlocks(), 512), 0.0,
        [&](const tbb::blocked_range<int>& range, double acc) {
          std::vector<double> r;
          for (int b = range.begin(); b < range.end(); ++b) {
            r.resize(t->rows(b));
            t->evaluateBlock(b, x.data(), r.data(), nullptr);
            for (double ri : r) acc += ri * ri;
          }
          return acc;
        },
        [](double a, double b) { return a + b; });
    e.push_back(t->weight() * sum);
  }
  return e;
}

}  // namespace hexweb::solve
