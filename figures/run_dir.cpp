#include "figures/run_dir.hpp"

#include <filesystem>
#include <map>

namespace cslens::figures {

RunDir::RunDir(std::string dir) : dir_(std::move(dir)) {
  if (!std::filesystem::is_directory(dir_))
    throw std::invalid_argument("run directory " + dir_ + " does not exist (make one with: cslens simulate --out " +
                                dir_ + ")");
}

std::string RunDir::path(const std::string& file) const { return (std::filesystem::path(dir_) / file).string(); }

bool RunDir::has(const std::string& file) const { return std::filesystem::is_regular_file(path(file)); }

std::string RunDir::require(const std::string& file) const {
  if (!has(file)) throw MissingInput(path(file) + " is missing; make it with: " + command_for(file, dir_));
  return path(file);
}

std::string command_for(const std::string& file, const std::string& d) {
  const std::map<std::string, std::string> cmd{
      {"world.h5", "cslens simulate --out " + d},
      {"eval.h5", "cslens simulate --out " + d},
      {"cae.h5", "cslens train-cae --data " + d + "/world.h5 --out " + d + "/cae.h5"},
      {"features.h5", "cslens encode --cae " + d + "/cae.h5 --data " + d + "/world.h5 --out " + d + "/features.h5"},
      {"eval_features.h5", "cslens encode --cae " + d + "/cae.h5 --data " + d + "/eval.h5 --bounds " + d +
                               "/features.h5 --out " + d + "/eval_features.h5"},
      {"model.h5", "cslens train-mtrnn --features " + d + "/features.h5 --out " + d + "/model.h5"},
      {"recognized.h5", "cslens recognize --model " + d + "/model.h5 --eval " + d + "/eval_features.h5 --out " + d +
                            "/recognized.h5"},
      {"recognized_grid.h5", "cslens recognize --targets recorded --model " + d + "/model.h5 --eval " + d +
                                 "/eval_features.h5 --out " + d + "/recognized_grid.h5"},
      {"executed.h5", "cslens execute --generated " + d + "/recognized.h5 --out " + d + "/executed.h5"},
      {"executed_grid.h5", "cslens execute --generated " + d + "/recognized_grid.h5 --out " + d + "/executed_grid.h5"},
      {"recognized_validation.h5", "cslens recognize --targets recorded --leave-one-out --model " + d + "/model.h5 --eval " + d +
                                       "/features.h5 --out " + d + "/recognized_validation.h5"},
      {"executed_validation.h5", "cslens execute --generated " + d + "/recognized_validation.h5 --out " + d + "/executed_validation.h5"},
      {"verdict.json", "cslens verdict --run " + d},
      {"verdict.md", "cslens verdict --run " + d},
      {"report.md", "cslens report --model " + d + "/model.h5 --purity --json-out " + d + "/report.json > " + d + "/report.md"},
      {"placement.json", "cslens place --model " + d + "/model.h5 --recognized " + d + "/recognized.h5 --json > " + d +
                             "/placement.json"},
      {"figures/README.md", "cslens figures --run " + d + " --out " + d + "/figures"},
      {"report.ipynb", "cslens export notebook --run " + d},
      {"report.html", "cslens export html --run " + d},
      {"projector/projector_config.pbtxt", "cslens export projector --run " + d},
      {"report.json", "cslens report --model " + d + "/model.h5 --purity --json-out " + d + "/report.json"},
      {"generated.h5", "cslens generate --model " + d + "/model.h5 --recognized " + d + "/recognized.h5 --cae " + d +
                           "/cae.h5 --out " + d + "/generated.h5"},
  };
  auto it = cmd.find(file);
  return it == cmd.end() ? "cslens reproduce --out " + d : it->second;
}

}  // namespace cslens::figures
