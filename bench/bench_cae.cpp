// CAE training and encoding throughput, the counterpart of ../shared/bench/torch_cae.py:
// the same architecture, image count, minibatch and thread count; uniform random images in [0, 1];
// Adam at lr 1e-3 on each block of the gradient as it is summed, as train-cae runs it; one warm-up of 4 minibatches, then
// one timed epoch. Prints one JSON object last.
// With --torch SCRIPT it then runs that PyTorch reference with the same arguments (OPENBLAS_CORETYPE
// and OPENBLAS_L2_SIZE unset, as its README asks) and prints both figures and their ratio.
// --conv im2col runs every convolution on the im2col reference path (as cslens --conv im2col);
// the default, auto, runs the kernel-4 stride-2 layers with >= 8 channels on Winograd.
// --precision bf16 runs the products with BF16 operands and FP32 sums (as cslens --precision bf16).
// --object-weight L times train-cae's object-weighted loss instead: each minibatch's weights are
// computed (augment.hpp) inside the timed epoch, as the trainer does; 0, the default, is plain MSE
// as in the reference.
//
//   bench_cae --threads 2 --images 5184 --batch 64 [--conv auto|im2col] [--precision fp32|bf16] [--object-weight L] [--torch ../shared/bench/torch_cae.py]
//             [--python /usr/bin/python3]
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/optim.hpp"
#include "nn/adam_kernel.hpp"
#include "nn/augment.hpp"
#include "nn/cae.hpp"
#include "nn/conv2d.hpp"
#include "nn/deconv2d.hpp"
#include "nn/runner.hpp"

using namespace cslens;
using namespace cslens::nn;

int main(int argc, char** argv) {
  int threads = 2, images = 5184, batch = 64;
  bool json_only = false;
  double object_weight = 0;
  std::string torch, python = "/usr/bin/python3", conv = "auto", precision = "fp32";
  for (int i = 1; i < argc; ++i) {
    auto next = [&]() { return i + 1 < argc ? std::atoi(argv[++i]) : 0; };
    if (!std::strcmp(argv[i], "--threads")) threads = next();
    else if (!std::strcmp(argv[i], "--images")) images = next();
    else if (!std::strcmp(argv[i], "--batch")) batch = next();
    else if (!std::strcmp(argv[i], "--json-only")) json_only = true;
    else if (!std::strcmp(argv[i], "--torch") && i + 1 < argc) torch = argv[++i];
    else if (!std::strcmp(argv[i], "--python") && i + 1 < argc) python = argv[++i];
    else if (!std::strcmp(argv[i], "--conv") && i + 1 < argc) conv = argv[++i];
    else if (!std::strcmp(argv[i], "--precision") && i + 1 < argc) precision = argv[++i];
    else if (!std::strcmp(argv[i], "--object-weight") && i + 1 < argc) object_weight = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_cae [--threads N] [--images N] [--batch N] [--json-only] [--conv auto|im2col] [--precision fp32|bf16] [--object-weight L] "
                           "[--torch SCRIPT] [--python PYTHON]\n");
      return 2;
    }
  }
  if (threads < 1 || images < 1 || batch < 1 || !(object_weight >= 0)) {
    std::fprintf(stderr, "bench_cae: --threads, --images and --batch must be positive, --object-weight >= 0\n");
    return 2;
  }
  if (conv != "auto" && conv != "im2col") {
    std::fprintf(stderr, "bench_cae: --conv must be auto or im2col\n");
    return 2;
  }
  if (precision != "fp32" && precision != "bf16") {
    std::fprintf(stderr, "bench_cae: --precision must be fp32 or bf16\n");
    return 2;
  }
  CaeConfig config;
  config.conv = parse_conv_algorithm(conv);
  config.precision = parse_precision(precision);
  Cae<float> model(config);
  int winograd_layers = 0;  // convolutions the model runs on Winograd
  for (int i = 0; i < model.num_layers(); ++i) {
    const auto* c = dynamic_cast<const Conv2d<float>*>(&model.layer(i));
    const auto* d = dynamic_cast<const Deconv2d<float>*>(&model.layer(i));
    winograd_layers += (c && c->algorithm() == ConvAlgorithm::Winograd) || (d && d->algorithm() == ConvAlgorithm::Winograd);
  }
  CaeRunner<float> runner(model, threads);
  const std::vector<float> p0 = model.init_params(0);
  Eigen::VectorXf p = Eigen::Map<const Eigen::VectorXf>(p0.data(), long(p0.size()));
  std::vector<float> grad;
  const long fs = model.frame_size();
  std::vector<float> X(size_t(images) * fs);  // (images, H, W, C)
  std::mt19937 rng(0);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (auto& v : X) v = u(rng);
  Adam<float> adam;
  std::vector<float> weight(object_weight > 0 ? size_t(batch) * fs : 0);  // (B, H, W, C)
  auto epoch = [&](long n) {
    for (long i = 0; i < n; i += batch) {
      const int B = int(std::min<long>(batch, n - i));
      if (object_weight > 0) object_weights(X.data() + i * fs, B * fs / 3, object_weight, weight.data());
      // Adam on each block of the summed gradient as the runner sums it, as train-cae does
      const Adam<float>::Step st = adam.begin_step(p.size());
      const AdamConstants k{st.b1, st.b2, st.step, st.inv_sqrt_c2, st.e};
      const CaeRunner<float>::Then update = [&](long i0, long i1) {
        adam_update(k, p.data(), grad.data(), adam.state.m.data(), adam.state.v.data(), i0, i1);
      };
      runner.loss_grad(p.data(), X.data() + i * fs, B, grad, object_weight > 0 ? weight.data() : nullptr, &update);
    }
  };
  using clock = std::chrono::steady_clock;
  epoch(std::min<long>(images, 4L * batch));  // warm-up
  auto cpu = []() {  // process CPU time (all threads), s
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  auto t0 = clock::now();
  const double c0 = cpu();
  epoch(images);
  const double dt = std::chrono::duration<double>(clock::now() - t0).count(), dcpu = cpu() - c0;
  std::vector<float> f(size_t(images) * model.config().features);
  t0 = clock::now();
  runner.encode(p.data(), X.data(), images, f.data());
  const double de = std::chrono::duration<double>(clock::now() - t0).count();
  // One Adam step over all parameters, as every MPI rank repeats it after the gradient exchange.
  t0 = clock::now();
  const int adam_steps = 20;
  for (int i = 0; i < adam_steps; ++i) adam.step(p, Eigen::Map<const Eigen::VectorXf>(grad.data(), p.size()));
  const double adam_ms = 1e3 * std::chrono::duration<double>(clock::now() - t0).count() / adam_steps;
  if (!json_only)
    std::printf("cslens, %d thread(s), conv %s (%d layers on Winograd), %s, object weight %g: %.2f s/epoch, %.0f images/s "
                "training, %.0f images/s encoding\n", threads, conv.c_str(), winograd_layers, precision.c_str(), object_weight, dt, images / dt,
                images / de);
  double torch_ips = 0;
  if (!torch.empty()) {
    const std::string cmd = "env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE " + python + " " + torch + " --threads " +
                            std::to_string(threads) + " --images " + std::to_string(images) + " --batch " +
                            std::to_string(batch) + " --json-only";
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
      char buf[4096];
      while (std::fgets(buf, sizeof buf, p)) out += buf;
      pclose(p);
    }
    const auto at = out.rfind("\"images_per_second\": ");
    if (at == std::string::npos) {
      std::fprintf(stderr, "bench_cae: the reference printed no images_per_second:\n%s\n", out.c_str());
      return 1;
    }
    torch_ips = std::atof(out.c_str() + at + 21);
    if (!json_only)
      std::printf("pytorch, %d thread(s): %.0f images/s training; cslens / pytorch = %.2f\n", threads, torch_ips,
                  images / dt / torch_ips);
  }
  std::printf("{\"impl\": \"cslens\", \"threads\": %d, \"images\": %d, \"batch\": %d, \"parameters\": %ld, "
              "\"conv\": \"%s\", \"precision\": \"%s\", \"winograd_layers\": %d, \"object_weight\": %g, "
              "\"seconds_per_epoch\": %.4f, \"cpu_seconds_per_epoch\": %.4f, \"images_per_second\": %.2f, "
              "\"encode_images_per_second\": %.2f, \"adam_step_ms\": %.3f",
              threads, images, batch, model.num_params(), conv.c_str(), precision.c_str(), winograd_layers, object_weight, dt, dcpu, images / dt,
              images / de, adam_ms);
  if (torch_ips > 0)
    std::printf(", \"pytorch_images_per_second\": %.2f, \"ratio\": %.3f", torch_ips, images / dt / torch_ips);
  std::printf("}\n");
  return 0;
}
