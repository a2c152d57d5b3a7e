// The processes of one run under MPI (`mpirun -np P cslens ...`): this process's rank and the few
// collectives that the trainers, recognition and the sweep need. Without mpirun, with one rank, or
// in a build without MPI there is one rank and every collective is a local copy.
//
// Work is split into a fixed number K of parts, never into P: rank r owns the contiguous parts
// share(K, r, P), and every sum over parts is taken in part order k = 0, 1, ..., K-1 whatever P is,
// so the result has the same bits for P = 1, 2, 4, ... (the trainers' reproducibility rule).
//
//   sum_in_order(own, n, K, sum):  sum[i] = ((g_0[i] + g_1[i]) + g_2[i]) + ... + g_{K-1}[i] on every
//     rank, own[j] pointing at this rank's j-th part (part share(K, r, P).begin + j) of n values;
//     done as a reduce-scatter by slices (rank q adds up slice q of all K parts, in part order) and
//     an all-gather of the slices: each rank sends and receives about (K / P + 1) n values per call.
//   gather(data, offsets):  part k occupies [offsets[k], offsets[k+1]) of data; after the call
//     every rank holds every part (an all-gather of the owners' blocks).
#pragma once
#include <cstdint>
#include <vector>

namespace cslens::ranks {

struct Span {
  long begin = 0, end = 0;
  long size() const { return end - begin; }
};

// [n r / P, n (r + 1) / P): the share of rank r of P in n items.
inline Span share(long n, int r, int P) { return {n * r / P, n * (r + 1) / P}; }

// Starts MPI when this process was launched by mpirun (OpenMPI's, or any PMI launcher's variables
// are set) unless CSLENS_SINGLE_PROCESS=1 (set for the children a cslens process starts).
void init(int* argc, char*** argv);
void finalize();                  // collective: every rank waits for the others here
[[noreturn]] void abort(int code);  // ends every rank (MPI_Abort), or this process alone
int rank();
int size();
inline bool root() { return rank() == 0; }
inline Span my_share(long n) { return share(n, rank(), size()); }

void sum_in_order(const float* const* own, long n, int K, float* sum);
void sum_in_order(const double* const* own, long n, int K, double* sum);
// The two halves of sum_in_order: only this rank's slice my_share(n) of sum is summed (the rest is
// left as it was), then every rank's slice of data to every rank. Between them a rank can update
// its slice alone (the optimiser step, each rank on its share of the parameters).
void reduce_scatter_in_order(const float* const* own, long n, int K, float* sum);
void reduce_scatter_in_order(const double* const* own, long n, int K, double* sum);
void all_gather_slices(float* data, long n);
void all_gather_slices(double* data, long n);
void gather(float* data, const std::vector<long>& offsets);
void gather(double* data, const std::vector<long>& offsets);
void gather(int* data, const std::vector<long>& offsets);
void gather(double* data, long K);  // one value per part: part k at data[k]
void gather(int* data, long K);
bool every(bool ok);  // true on every rank when ok is true on every rank
void barrier();

// Bytes this rank sent to other ranks so far (payload of the collectives above).
uint64_t bytes_sent();
// Wall time this rank spent inside them (the transfer and the wait for slower ranks).
double seconds_communicating();

}  // namespace cslens::ranks
