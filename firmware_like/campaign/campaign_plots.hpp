#pragma once
// The campaign's PNG plots, drawn with OpenCV's imgproc and written with imwrite: the pose-error
// distribution, the latency histogram (each with the goal and the source's figure marked) and
// the per-trial outcomes (one cell per trial, coloured by outcome, in trial order).
#include <string>
#include <vector>

#include "campaign/campaign_summary.hpp"

namespace labmm::firmware::campaign {

struct Marker {
  double value;
  std::string label;
};

// A histogram of `values` over [0, x_max] (x_max <= 0: chosen from the data) in `bins` bins.
// False when the file cannot be written.
bool plot_histogram(const std::string& path, const std::vector<double>& values,
                    const std::string& title, const std::string& x_label, int bins, double x_max,
                    const std::vector<Marker>& markers);

bool plot_outcomes(const std::string& path,
                   const std::vector<std::pair<std::uint64_t, std::string>>& trial_outcomes);

// pose_error.png, latency.png, outcomes.png in `dir`. False when one could not be written.
bool write_campaign_plots(const std::string& dir, const CampaignSummary& summary);

}  // namespace labmm::firmware::campaign
