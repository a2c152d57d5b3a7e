#include "core/ranks.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#ifdef CSLENS_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C interface only
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace cslens::ranks {
namespace {

int g_rank = 0, g_size = 1;
#ifdef CSLENS_HAVE_MPI
bool g_mpi = false;  // MPI_Init was called
#endif
uint64_t g_sent = 0;
double g_comm_seconds = 0;  // wall time inside the collectives (transfer and waiting for the others)

struct CommTimer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  ~CommTimer() { g_comm_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

bool env_set(const char* name) {
  const char* v = std::getenv(name);
  return v && *v;
}

bool launched_by_mpirun() {
  return env_set("OMPI_COMM_WORLD_SIZE") || env_set("PMIX_RANK") || env_set("PMI_SIZE") || env_set("PMI_RANK");
}

#ifndef CSLENS_HAVE_MPI
long launcher_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (env_set(name)) return std::atol(std::getenv(name));
  return 1;
}
#endif

#ifdef CSLENS_HAVE_MPI
template <class T> MPI_Datatype type_of();
template <> MPI_Datatype type_of<float>() { return MPI_FLOAT; }
template <> MPI_Datatype type_of<double>() { return MPI_DOUBLE; }
template <> MPI_Datatype type_of<int>() { return MPI_INT; }

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char msg[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, msg, &len);
  throw std::runtime_error(std::string("MPI ") + what + " failed on rank " + std::to_string(g_rank) + ": " +
                           std::string(msg, size_t(len)));
}

int as_int(long n) {
  if (n < 0 || n > 0x7fffffffL) throw std::length_error("an MPI message of " + std::to_string(n) + " values is too long");
  return int(n);
}
#endif

template <class T>
void sum_local(const T* const* part, long n, int K, T* sum) {  // part k at part[k]
  std::memcpy(sum, part[0], size_t(n) * sizeof(T));
  for (int k = 1; k < K; ++k) {
    const T* g = part[k];
    for (long i = 0; i < n; ++i) sum[i] += g[i];
  }
}

template <class T>
void all_gather_slices_t(T* data, long n) {
  if (g_size == 1) return;
#ifdef CSLENS_HAVE_MPI
  const CommTimer timer;
  const int P = g_size;
  std::vector<int> count(P), at(P);
  for (int q = 0; q < P; ++q) {
    const Span s = share(n, q, P);
    count[q] = as_int(s.size());
    at[q] = as_int(s.begin);
  }
  g_sent += uint64_t(count[g_rank]) * sizeof(T) * uint64_t(P - 1);
  check(MPI_Allgatherv(MPI_IN_PLACE, 0, type_of<T>(), data, count.data(), at.data(), type_of<T>(), MPI_COMM_WORLD),
        "all-gather");
#endif
}

template <class T>
void reduce_scatter_t(const T* const* own, long n, int K, T* sum) {
  if (K < 1) throw std::invalid_argument("sum_in_order: at least one part");
  if (g_size == 1) return sum_local(own, n, K, sum);
#ifdef CSLENS_HAVE_MPI
  const CommTimer timer;
  const int P = g_size, r = g_rank;
  const Span mine = share(K, r, P), my_slice = share(n, r, P);
  std::vector<int> send_count(P), send_at(P), recv_count(P), recv_at(P);
  std::vector<T> send(size_t(mine.size() * n)), recv(size_t(long(K) * my_slice.size()));
  long at = 0;
  for (int q = 0; q < P; ++q) {  // to rank q: slice q of each of my parts, in part order
    const Span s = share(n, q, P);
    send_at[q] = as_int(at);
    for (long k = 0; k < mine.size(); ++k) {
      std::memcpy(send.data() + at, own[k] + s.begin, size_t(s.size()) * sizeof(T));
      at += s.size();
    }
    send_count[q] = as_int(at) - send_at[q];
    if (q != r) g_sent += uint64_t(send_count[q]) * sizeof(T);
  }
  at = 0;
  for (int q = 0; q < P; ++q) {  // from rank q: my slice of each of its parts; sources in rank order = part order
    recv_at[q] = as_int(at);
    recv_count[q] = as_int(share(K, q, P).size() * my_slice.size());
    at += recv_count[q];
  }
  check(MPI_Alltoallv(send.data(), send_count.data(), send_at.data(), type_of<T>(), recv.data(), recv_count.data(),
                      recv_at.data(), type_of<T>(), MPI_COMM_WORLD),
        "all-to-all");
  std::vector<const T*> slices(static_cast<size_t>(K));  // parts 0..K-1 of my slice, in order
  for (int k = 0; k < K; ++k) slices[size_t(k)] = recv.data() + long(k) * my_slice.size();
  sum_local(slices.data(), my_slice.size(), K, sum + my_slice.begin);
#endif
}

template <class T>
void gather_t(T* data, const std::vector<long>& offsets) {
  if (offsets.size() < 2) throw std::invalid_argument("gather: at least one part");
  if (g_size == 1) return;
#ifdef CSLENS_HAVE_MPI
  const CommTimer timer;
  const int P = g_size, K = int(offsets.size()) - 1;
  std::vector<int> count(P), at(P);
  for (int q = 0; q < P; ++q) {
    const Span s = share(K, q, P);
    at[q] = as_int(offsets[size_t(s.begin)]);
    count[q] = as_int(offsets[size_t(s.end)] - offsets[size_t(s.begin)]);
  }
  g_sent += uint64_t(count[g_rank]) * sizeof(T) * uint64_t(P - 1);
  check(MPI_Allgatherv(MPI_IN_PLACE, 0, type_of<T>(), data, count.data(), at.data(), type_of<T>(), MPI_COMM_WORLD),
        "all-gather");
#endif
}

}  // namespace

void init(int* argc, char*** argv) {
  if (env_set("CSLENS_SINGLE_PROCESS") || !launched_by_mpirun()) return;
#ifdef CSLENS_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);  // threads compute; the main thread communicates
  g_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#else
  if (launcher_size() > 1)
    throw std::runtime_error("this cslens was built without MPI, but mpirun started " + std::to_string(launcher_size()) +
                             " copies of it; rebuild with libopenmpi-dev installed, or run one process");
#endif
}

void finalize() {
#ifdef CSLENS_HAVE_MPI
  if (g_mpi) MPI_Finalize();
  g_mpi = false;
#endif
}

void abort(int code) {
  std::fflush(nullptr);
#ifdef CSLENS_HAVE_MPI
  if (g_mpi && g_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::_Exit(code);
}

int rank() { return g_rank; }
int size() { return g_size; }
uint64_t bytes_sent() { return g_sent; }
double seconds_communicating() { return g_comm_seconds; }

void reduce_scatter_in_order(const float* const* own, long n, int K, float* sum) { reduce_scatter_t(own, n, K, sum); }
void all_gather_slices(float* data, long n) { all_gather_slices_t(data, n); }
void reduce_scatter_in_order(const double* const* own, long n, int K, double* sum) { reduce_scatter_t(own, n, K, sum); }
void all_gather_slices(double* data, long n) { all_gather_slices_t(data, n); }
void sum_in_order(const float* const* own, long n, int K, float* sum) {
  reduce_scatter_t(own, n, K, sum);
  all_gather_slices_t(sum, n);
}
void sum_in_order(const double* const* own, long n, int K, double* sum) {
  reduce_scatter_t(own, n, K, sum);
  all_gather_slices_t(sum, n);
}

bool every(bool ok) {
  if (g_size == 1) return ok;
  std::vector<int> all(size_t(g_size), 0);
  all[size_t(g_rank)] = ok ? 1 : 0;
  gather(all.data(), long(g_size));
  for (int v : all)
    if (!v) return false;
  return true;
}
void gather(float* data, const std::vector<long>& offsets) { gather_t(data, offsets); }
void gather(double* data, const std::vector<long>& offsets) { gather_t(data, offsets); }
void gather(int* data, const std::vector<long>& offsets) { gather_t(data, offsets); }

namespace {
std::vector<long> one_per_part(long K) {  // offsets 0, 1, ..., K
  std::vector<long> at(size_t(K) + 1);
  for (long k = 0; k <= K; ++k) at[size_t(k)] = k;
  return at;
}
}  // namespace

void gather(double* data, long K) { gather_t(data, one_per_part(K)); }
void gather(int* data, long K) { gather_t(data, one_per_part(K)); }

void barrier() {
#ifdef CSLENS_HAVE_MPI
  if (g_size > 1) check(MPI_Barrier(MPI_COMM_WORLD), "barrier");
#endif
}


}  // namespace cslens::ranks
