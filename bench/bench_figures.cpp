// Benchmark: the whole figure set of a run (`cslens figures`), target <= 10 s on this machine.
// The run: the real world.h5 and eval.h5 of --world DIR (symlinked) plus synthetic model outputs
// (figures/synthetic_run.hpp: model.h5, recognized.h5 with generated joints, generated.h5 with
// frames), so every figure is made, including the re-execution of the generated motions.
//   ./build/bench/bench_figures --world runs/world [--repeat 3] [--out DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "figures/all_figures.hpp"
#include "figures/synthetic_run.hpp"

int main(int argc, char** argv) {
  std::string world = "runs/world", out;
  int repeat = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--world")) world = argv[i + 1];
    else if (!std::strcmp(argv[i], "--repeat")) repeat = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else return std::fprintf(stderr, "usage: bench_figures --world DIR [--repeat N] [--out DIR]\n"), 2;
  }
  namespace fs = std::filesystem;
  const fs::path run = fs::temp_directory_path() / ("cslens-bench-figures-" + std::to_string(::getpid()));
  fs::create_directories(run);
  for (const char* f : {"world.h5", "eval.h5"}) {
    const fs::path src = fs::absolute(fs::path(world) / f);
    if (!fs::exists(src)) return std::fprintf(stderr, "%s is missing; make it with: cslens simulate --out %s\n", src.c_str(), world.c_str()), 1;
    fs::create_symlink(src, run / f);
  }
  cslens::figures::SyntheticRunOptions so;
  so.world = false;
  cslens::figures::write_synthetic_run(run.string(), so);
  const bool keep = !out.empty();
  if (!keep) out = (run / "figures").string();
  std::vector<double> secs;
  std::vector<cslens::figures::FigureOutcome> last;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    last = cslens::figures::make_figures(cslens::figures::RunDir(run.string()), out, {});
    secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  for (auto& o : last)
    std::printf("%-24s %6.2f s  %zu files%s%s\n", o.figure.c_str(), o.seconds, o.files.size(), o.skipped.empty() ? "" : "  SKIPPED: ",
                o.skipped.c_str());
  std::sort(secs.begin(), secs.end());
  std::printf("whole figure set: min %.2f s, median %.2f s over %d runs (target <= 10 s); %s\n", secs.front(),
              secs[secs.size() / 2], repeat, keep ? ("figures in " + out).c_str() : "figures removed (--out DIR keeps them)");
  std::error_code ec;
  fs::remove_all(run, ec);  // the symlinks, the synthetic files and (without --out) the figures
  return 0;
}
