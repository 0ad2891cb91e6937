#pragma once
// The source's table (issue 10) with labmm's figures beside it: as aligned text for the
// terminal, as rows in JSON, and inside report.md.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign_summary.hpp"

namespace labmm::firmware::campaign {

struct MetricRow {
  std::string key;     // the summary.json name
  std::string metric;  // what it measures
  std::string source;  // the source paper's figure
  std::string goal;    // labmm's goal
  std::string labmm;   // measured ("n/a" without data)
  std::optional<bool> met;
};

std::vector<MetricRow> metric_rows(const CampaignSummary& s);
std::string format_table(const std::vector<MetricRow>& rows);
nlohmann::json rows_json(const std::vector<MetricRow>& rows);

struct ReportContext {
  std::string title;                 // "Campaign seed 7, 100 trials" / "Merged: ..."
  std::vector<std::string> details;  // bullet lines (scenario, shard, wall time, ...)
};

std::string format_report_md(const CampaignSummary& s, const ReportContext& context);

}  // namespace labmm::firmware::campaign
