#include "campaign/trial_record.hpp"

#include "campaign/trial_set.hpp"

namespace labmm::firmware::campaign {

using nlohmann::json;

json TrialRecord::to_json() const {
  json j = {
      {"trial", trial},       {"trial_seed", trial_seed},       {"campaign_seed", campaign_seed},
      {"scenario", scenario}, {"status", ok ? "ok" : "failed"}, {"wall_time_s", wall_time_s}};
  if (peak_rss_mb) j["peak_rss_mb"] = *peak_rss_mb;
  if (ok) {
    j["result"] = result;
  } else {
    j["reason"] = reason;
  }
  return j;
}

std::optional<TrialRecord> TrialRecord::from_json(const json& j, std::string& error) {
  if (!j.is_object()) {
    error = "not a JSON object";
    return std::nullopt;
  }
  const auto need = [&](const char* key, bool (json::*is)() const noexcept) {
    if (!j.contains(key) || !(j.at(key).*is)()) {
      error = std::string("key '") + key + "' missing or of the wrong type";
      return false;
    }
    return true;
  };
  if (!need("trial", &json::is_number_unsigned) || !need("trial_seed", &json::is_number_unsigned) ||
      !need("campaign_seed", &json::is_number_unsigned) || !need("scenario", &json::is_string) ||
      !need("status", &json::is_string) || !need("wall_time_s", &json::is_number)) {
    return std::nullopt;
  }
  TrialRecord r;
  r.trial = j["trial"].get<std::uint64_t>();
  r.trial_seed = j["trial_seed"].get<std::uint64_t>();
  r.campaign_seed = j["campaign_seed"].get<std::uint64_t>();
  r.scenario = j["scenario"].get<std::string>();
  r.wall_time_s = j["wall_time_s"].get<double>();
  // The seed is a function of the campaign seed and the index (trial_set.hpp): a record whose
  // seed does not match its index is not a trial of that campaign (a hand-edit, another file).
  if (r.trial_seed != campaign::trial_seed(r.campaign_seed, r.trial)) {
    error = "trial " + std::to_string(r.trial) + " of campaign seed " +
            std::to_string(r.campaign_seed) + " has trial_seed " + std::to_string(r.trial_seed) +
            ", not " + std::to_string(campaign::trial_seed(r.campaign_seed, r.trial));
    return std::nullopt;
  }
  if (j.contains("peak_rss_mb")) {  // absent in logs written before it was measured
    if (!need("peak_rss_mb", &json::is_number)) return std::nullopt;
    r.peak_rss_mb = j["peak_rss_mb"].get<double>();
  }
  const std::string status = j["status"].get<std::string>();
  if (status == "ok") {
    if (!need("result", &json::is_object)) return std::nullopt;
    r.ok = true;
    r.result = j["result"];
    std::string why;
    // A record written by this code always holds a checked document; re-check what a hand-edit
    // or another version could have changed, so the summary never meets a missing key.
    if (!parse_sim_result(r.result.dump(), r.trial_seed, why)) {
      error = "result: " + why;
      return std::nullopt;
    }
  } else if (status == "failed") {
    if (!need("reason", &json::is_string)) return std::nullopt;
    r.reason = j["reason"].get<std::string>();
  } else {
    error = "status '" + status + "' is neither ok nor failed";
    return std::nullopt;
  }
  return r;
}

bool TrialRecord::same_trial_result(const TrialRecord& o) const {
  if (trial != o.trial || trial_seed != o.trial_seed || campaign_seed != o.campaign_seed ||
      scenario != o.scenario || ok != o.ok) {
    return false;
  }
  if (!ok) return reason == o.reason;
  return result.value("hash", "") == o.result.value("hash", "") &&
         result.value("outcome", "") == o.result.value("outcome", "");
}

std::optional<json> parse_sim_result(const std::string& text, std::uint64_t expected_seed,
                                     std::string& error) {
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    const std::string head = text.substr(0, 120);
    error = "stdout is not one JSON object: '" + head + (text.size() > 120 ? "...'" : "'");
    return std::nullopt;
  }
  struct Key {
    const char* name;
    bool (json::*is)() const noexcept;
  };
  const Key top[] = {{"hash", &json::is_string},       {"seed", &json::is_number_unsigned},
                     {"outcome", &json::is_string},    {"grasp_success", &json::is_boolean},
                     {"sim_time_s", &json::is_number}, {"perception", &json::is_object}};
  for (const Key& k : top) {
    if (!j.contains(k.name) || !(j.at(k.name).*k.is)()) {
      error = std::string("key '") + k.name + "' missing or of the wrong type";
      return std::nullopt;
    }
  }
  if (j["seed"].get<std::uint64_t>() != expected_seed) {
    error = "the child answered seed " + std::to_string(j["seed"].get<std::uint64_t>()) +
            " for trial seed " + std::to_string(expected_seed);
    return std::nullopt;
  }
  const json& p = j["perception"];
  const Key counts[] = {{"frames", &json::is_number_unsigned},
                        {"true_positives", &json::is_number_unsigned},
                        {"false_positives", &json::is_number_unsigned},
                        {"false_negatives", &json::is_number_unsigned},
                        {"true_negatives", &json::is_number_unsigned},
                        {"tracking_frames", &json::is_number_unsigned},
                        {"tracking_ok_frames", &json::is_number_unsigned},
                        {"pose_error_mm", &json::is_array},
                        {"latency_ms", &json::is_array}};
  for (const Key& k : counts) {
    if (!p.contains(k.name) || !(p.at(k.name).*k.is)()) {
      error = std::string("key 'perception.") + k.name + "' missing or of the wrong type";
      return std::nullopt;
    }
  }
  for (const char* arr : {"pose_error_mm", "latency_ms"}) {
    for (const json& v : p[arr]) {
      if (!v.is_number()) {
        error = std::string("perception.") + arr + " holds a non-number";
        return std::nullopt;
      }
    }
  }
  if (p["tracking_ok_frames"].get<std::uint64_t>() > p["tracking_frames"].get<std::uint64_t>()) {
    error = "perception.tracking_ok_frames exceeds perception.tracking_frames";
    return std::nullopt;
  }
  return j;
}

}  // namespace labmm::firmware::campaign
