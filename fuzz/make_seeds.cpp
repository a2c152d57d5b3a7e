// Writes the small valid inputs that fuzz/make-corpus turns into the seed corpus: a dataset of tiny
// frames, a features file with experiments, .npy and CSV points and labels. The files that need a
// trained model (CAE, MTRNN, recognition, generation) are then made by the cslens commands.
#include <cstdio>
#include <fstream>
#include <string>

#include "core/dataset.hpp"
#include "core/npy.hpp"
#include "mtrnn_test_util.hpp"
#include "nn_synthetic.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  cslens::write_dataset(dir + "/dataset.h5", cslens::nntest::synthetic_dataset(2, 3, 8, 16));
  mtrnn_test::SyntheticFeatures sf;
  sf.experiments = true;
  sf.write(dir + "/features.h5");
  const double pts[12] = {0.1, 0.2, 0.3, 1.1, 1.2, 1.3, 2.1, 2.2, 2.3, -0.5, 0.25, 4.0};
  cslens::npy::write_f64(dir + "/points.npy", pts, {4, 3});
  std::ofstream(dir + "/points.csv") << "0.1,0.2,0.3\n1.1,1.2,1.3\n2.1,2.2,2.3\n-0.5,0.25,4e0\n";
  std::ofstream(dir + "/labels.csv") << "tool,object\nstick,ball\nrake,tall box\nstick,\"short, box\"\nrake,ball\n";
  std::ofstream(dir + "/labels.tsv") << "tool\tobject\nstick\tball\nrake\ttall box\n";
  return 0;
}
