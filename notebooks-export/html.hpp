// `cslens export html`: one self-contained HTML file of a run (no network, no server, every image
// inline): the verdict, the cluster metrics, every figure, and an interactive explorer of the Cs(0)
// space (explorer/explorer.js): a 3-D scatter of chosen principal components in the figures' PCA
// basis and sign rule, coloured by any factor with colour-blind-safe palettes, hover labels, a
// click that shows a point's frames beside its goal, hidden-state trajectories with a time slider,
// and export of the view as PNG, SVG and CSV; the view's state is kept in the URL.
#pragma once
#include <string>

#include "notebooks-export/run_export.hpp"

namespace cslens::exports {

// The page's text (what write_html writes).
// `components`: the first view's axes, as the figures' (1-based, "1,4,6"); the first three when the
// basis has fewer.
std::string html_page(const RunExport& r, const figures::RunDir& run, const std::string& components = "1,4,6");
void write_html(const RunExport& r, const figures::RunDir& run, const std::string& out,
                const std::string& components = "1,4,6");

}  // namespace cslens::exports
