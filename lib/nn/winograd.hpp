// Winograd convolution for the CAE's stride-2, kernel-4, padding-1 layers, channels last.
//
// Dimension legend: B = batch, (H, W, C) in, (Ho, Wo, Co) out, Ho = floor(H/2) (k 4, s 2, p 1),
//                   C4 = 4*C, m = output tile side, a = m + 1 = input tile side,
//                   T = B * ceil(Ho/m) * ceil(Wo/m) = tiles, xi = (xi1, xi2) in a x a.
//
// 1. Space to depth. With the kernel row i = 2 ka + r (ka, r in {0, 1}) and z_r[u] = x[2u + r - 1],
//      y[oh] = sum_i w[i] x[2 oh - 1 + i] = sum_{ka, r} w[2 ka + r] z_r[oh + ka],
//    so, in both axes, the convolution is a stride-1 2x2 convolution of the phase image
//      Z[u, v, (r, s, c)] = x[2u + r - 1, 2v + s - 1, c]        (H/2+1, W/2+1, C4), 0 outside x
//    with the split weight w2[o, ka, kb, (r, s, c)] = w[o, 2 ka + r, 2 kb + s, c].
// 2. Winograd F(m x m, 2 x 2) on Z (Toom-Cook, derived in winograd.cpp): per tile t (m x m outputs
//    from an a x a tile of Z, tiles overlapping by one row and column),
//      y_t = AT [ (G w2 G') (.) (BT z_t B) ] AT'      (.) = element-wise in xi, summed over C4,
//    i.e. a*a channel GEMMs  M_xi [Co, T] = U_xi' V_xi  with U = G w2 G', V = BT z B, then y = AT M A.
//    Multiplications per output: a^2 C4 / m^2 instead of 4 C4 (m = 4: 2.56x fewer).
// 3. Gradients are the exact transposes of the same maps (see the adjoint functions):
//      dM = A dy AT (per tile, dy = 0 beyond the edge), dU_xi = V_xi dM_xi', dw += G' dU G,
//      dV_xi = U_xi dM_xi,  dx = sum_t scatter(B dV_t BT).
// The transposed convolution (Deconv2d) is the adjoint of a convolution over its output geometry,
// so its forward runs the dx chain and its dx the forward chain.
//
// Buffers (column-major slabs, one per xi, as the GEMMs read them):
//   U (a*a, Co, C4)  = [C4, Co] per xi     V, dV (a*a, T, C4) = [C4, T] per xi
//   M, dM (a*a, T, Co) = [Co, T] per xi
// Accuracy: exact in exact arithmetic; in float the transforms' sums of up to a*a terms cost a few
// ulps more than im2col: at the CAE's sizes at most 5.4e-6 of the largest value with m = 4 and
// 8.5e-7 with m = 3 (im2col: 9.6e-7); the tests allow 2e-5.
#pragma once
#include <string>
#include <vector>

#include "nn/gemm.hpp"
#include "nn/patches.hpp"

namespace cslens::nn {

// Which kernel a convolution layer runs. Auto: Winograd where it fits (winograd_fits). It is part of
// the CAE's configuration (CaeConfig::conv), chosen by the caller; the library never reads the
// environment.
enum class ConvAlgorithm { Auto, Im2col, Winograd };
ConvAlgorithm parse_conv_algorithm(const std::string& s);  // auto | winograd | im2col; throws naming s
// The command line's default for --conv: CSLENS_NN_CONV if set (auto, winograd or im2col), else Auto.
ConvAlgorithm conv_algorithm_from_env();
std::string conv_algorithm_name(ConvAlgorithm a);  // "auto", "im2col", "winograd"

// Kernel 4, stride 2, padding 1 and at least 8 input channels (fewer make the channel GEMMs too
// thin to gain: the 3-channel frame layers stay on im2col).
bool winograd_fits(const PatchGeometry& g);

template <class Scalar>
class StridedWinograd {
 public:
  // g: the convolution's input geometry (kernel 4, stride 2, padding 1); m = 2, 3, 4 or 0 for the
  // m of fewest multiplications on this output size. Throws std::invalid_argument otherwise.
  // prec: how the channel products compute (gemm.hpp).
  StridedWinograd(const PatchGeometry& g, int out_channels, int m = 0, Precision prec = Precision::Fp32);
  int tile() const { return m_; }
  long filter_size() const { return long(a_) * a_ * co_ * c4_; }           // U, dU
  long input_size(int B) const { return long(a_) * a_ * tiles(B) * c4_; }  // V, dV
  long output_size(int B) const { return long(a_) * a_ * tiles(B) * co_; } // M, dM
  long tiles(int B) const { return long(B) * ty_ * tx_; }                   // T

  void filter(const Scalar* w, Scalar* U) const;                   // U = G w2 G'      (w row-major [Co, 4, 4, C])
  void filter_adjoint(const Scalar* dU, Scalar* dw) const;         // dw += G' dU G
  void input(const Scalar* x, int B, Scalar* V) const;             // V = BT z B       (x (B, H, W, C))
  // dx (B, H, W, C) = sum_t scatter(B dV BT) + init, init[c] per channel (null: 0); overwrites dx.
  void input_adjoint(const Scalar* dV, int B, const Scalar* init, Scalar* dx) const;
  void output(const Scalar* M, int B, const Scalar* bias, Scalar* y) const;  // y = AT M A + bias (null: 0)
  void output_adjoint(const Scalar* dy, int B, Scalar* dM) const;            // dM = A dy AT

  void multiply(const Scalar* U, const Scalar* V, int B, Scalar* M) const;             // M_xi = U_xi' V_xi
  void multiply_input_grad(const Scalar* U, const Scalar* dM, int B, Scalar* dV) const;  // dV_xi = U_xi dM_xi
  void multiply_filter_grad(const Scalar* V, const Scalar* dM, int B, Scalar* dU) const; // dU_xi = V_xi dM_xi'

 private:
  PatchGeometry g_;
  Precision prec_;
  int co_, m_, a_, ho_, wo_, ty_, tx_;
  long c4_;
  // Row-major transform matrices: AT [m, a], A [a, m], BT [a, a], Bm [a, a], G [a, 2], GT [2, a]
  std::vector<Scalar> AT_, A_, BT_, Bm_, G_, GT_;
};

}  // namespace cslens::nn
