#pragma once
// The campaign's report.md: a metrics table per scenario over controllers (and seeds), the plots.
#include <string>
#include <vector>

#include "experiment/experiment.hpp"

namespace sftc::sil {

struct PlotOutcome {
  bool ok = false;
  std::string message;               ///< why not, when !ok
  std::vector<std::string> figures;  ///< paths relative to the campaign folder
};

struct CampaignInfo {
  double tau_s = 0, period_s = 0;
  unsigned jobs = 1;
  double elapsed_s = 0;
  std::string seeds;                ///< e.g. "1..10 (synchronous-faults 1..50)"
  std::vector<std::string> errors;  ///< runs that could not be done or written
};

/// Markdown for `records`; scenarios in built-in order, controllers in controller_variant order.
std::string campaign_report_markdown(const std::vector<RunRecord>& records,
                                     const CampaignInfo& info, const PlotOutcome& plots);

}  // namespace sftc::sil
