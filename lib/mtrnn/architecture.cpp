#include "mtrnn/architecture.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cslens::mtrnn {

Architecture Architecture::grouped(int n_io, int n_cf, int n_cs, double tau_io, double tau_cf,
                                   double tau_cs, int n_image) {
  Architecture a;
  a.n_io = n_io;
  a.n_cf = n_cf;
  a.n_cs = n_cs;
  a.n_image = n_image;
  if (n_io < 0 || n_cf < 0 || n_cs < 0)
    throw std::invalid_argument("MTRNN group sizes must be non-negative");
  a.tau.assign(n_io, tau_io);
  a.tau.insert(a.tau.end(), n_cf, tau_cf);
  a.tau.insert(a.tau.end(), n_cs, tau_cs);
  a.validate();
  return a;
}

void Architecture::validate() const {
  if (n_io < 1) throw std::invalid_argument("MTRNN needs at least one IO node (n_io >= 1)");
  if (n_cf < 0 || n_cs < 1)
    throw std::invalid_argument("MTRNN needs n_cf >= 0 and at least one Cs node (n_cs >= 1)");
  if (n_image < 0 || n_image > n_io)
    throw std::invalid_argument("MTRNN n_image must lie in [0, n_io], got " + std::to_string(n_image) +
                                " with n_io " + std::to_string(n_io));
  if (int(tau.size()) != N())
    throw std::invalid_argument("MTRNN tau has " + std::to_string(tau.size()) + " entries, expected N = " +
                                std::to_string(N()));
  for (size_t i = 0; i < tau.size(); ++i)
    if (!(tau[i] >= 1.0) || !std::isfinite(tau[i]))
      throw std::invalid_argument("MTRNN time constant tau[" + std::to_string(i) + "] must be >= 1");
  if (!mask.empty() && mask.size() != size_t(N()) * N())
    throw std::invalid_argument("MTRNN connectivity mask has " + std::to_string(mask.size()) +
                                " entries, expected N*N = " + std::to_string(N() * N()));
}

void Architecture::cut_io_cs() {
  const int n = N();
  if (mask.empty()) mask.assign(size_t(n) * n, 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const bool io_i = i < n_io, io_j = j < n_io, cs_i = i >= cs_begin(), cs_j = j >= cs_begin();
      if ((io_i && cs_j) || (cs_i && io_j)) mask[size_t(i) * n + j] = 0;
    }
}

std::string Architecture::describe() const {
  std::ostringstream s;
  s << "IO " << n_io << " (tau " << tau[0] << ") / Cf " << n_cf;
  if (n_cf > 0) s << " (tau " << tau[n_io] << ")";
  s << " / Cs " << n_cs << " (tau " << tau[cs_begin()] << ")";
  if (masked()) s << ", masked";
  return s.str();
}

}  // namespace cslens::mtrnn
