// Reading points and labels for the analysis, whoever made them.
//
// Points (N, D) from:
//   file.npy              numpy float32/float64 (any real dtype) 2-D array; object arrays refused
//   file.csv / file.tsv   one point per line, comma or tab separated; a first line holding any
//                         non-numeric field is a header and is skipped
//   file.h5:/group/name   a 2-D numeric HDF5 dataset
// Labels from a CSV/TSV file with a header line (columns chosen by name), or from HDF5 string
// datasets (an MTRNN checkpoint's /labels/*).
// Checkpoints: model.h5 ("cslens-mtrnn") gives /cs0 float64 (N, Cs) and /labels/{tool,...};
// recognized.h5 ("cslens-recognition") gives /cs0 (E, Cs) and /experiments/name (E).
// Every error is a std::runtime_error (file problems) or std::invalid_argument (caller's choice)
// naming the file, the line or dataset, and the shape or value at fault.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

// Label columns by name, each (N) strings, plus the file they came from (for messages).
struct LabelTable {
  std::string source;
  std::vector<std::string> names;                            // column order
  std::map<std::string, std::vector<std::string>> columns;   // name -> (N)
  size_t rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
  // Throws std::invalid_argument("unknown label column 'x' in <source>; columns: a, b, c").
  const std::vector<std::string>& column(const std::string& name) const;
};

struct ModelPoints {
  Points points;       // (N, Cs)
  LabelTable labels;   // /labels/*
};

struct RecognizedPoints {
  Points points;                   // (E, Cs)
  std::vector<std::string> names;  // (E) experiment names ("0", "1", ... when absent)
};

Points load_points(const std::string& spec);  // finiteness checked (row and column named)
LabelTable load_label_table(const std::string& path);  // CSV / TSV with a header
ModelPoints load_model(const std::string& path);
RecognizedPoints load_recognized(const std::string& path);

// Splits "file.h5:/a/b" into ("file.h5", "/a/b"); returns false when spec has no ":/".
bool split_h5_spec(const std::string& spec, std::string& file, std::string& dataset);
// Parses one CSV/TSV line (double quotes allowed around fields, "" inside quotes).
std::vector<std::string> split_delimited(const std::string& line, char sep);
char delimiter_for(const std::string& path);  // '\t' for .tsv / .tab, else ','

}  // namespace cslens::analysis
