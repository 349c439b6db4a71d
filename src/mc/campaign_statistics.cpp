#include "mc/campaign_statistics.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "mc/column_spill.hpp"
#include "mc/statistics.hpp"
#include "output/run_record.hpp"

namespace rocket6::mc {
namespace {

nlohmann::json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json SummaryJson(const SampleSummary& s) {
  return {{"count", s.count},
          {"mean", OrNull(s.mean)},
          {"sigma", OrNull(s.sigma)},
          {"min", OrNull(s.min)},
          {"max", OrNull(s.max)},
          {"p5", OrNull(s.p5)},
          {"p50", OrNull(s.p50)},
          {"p95", OrNull(s.p95)},
          {"mean_ci95", {OrNull(s.mean_ci95_lo), OrNull(s.mean_ci95_hi)}},
          {"sigma_ci95", {OrNull(s.sigma_ci95_lo), OrNull(s.sigma_ci95_hi)}}};
}

// One pass over the rows: the counts, and the metric values of each run that reached an
// insertion handed to `insertion` (in run order).
class RowCounter {
 public:
  explicit RowCounter(const std::vector<std::string>& columns) {
    const auto column = [&](const std::string& name) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
    };
    status_ = column("status");
    ROCKET6_CHECK(status_ >= 0);
    exceeded_ = column("envelope_exceeded");
    std::vector<std::string> names(std::begin(kCampaignMetrics), std::end(kCampaignMetrics));
    // Navigation errors at insertion, when the runs have them.
    for (const auto& c : columns) {
      if (c.rfind("nav_", 0) == 0) names.push_back(c);
    }
    for (const auto& name : names) {
      const int col = column(name);
      if (col < 0) continue;
      metric_names_.push_back(name);
      metric_columns_.push_back(col);
    }
    const auto metric = [&](const char* name) {
      const auto it = std::find(metric_names_.begin(), metric_names_.end(), name);
      return it == metric_names_.end() ? -1 : static_cast<int>(it - metric_names_.begin());
    };
    ellipse_x_ = metric("radius_error_m");
    ellipse_y_ = metric("speed_error_mps");
  }

  // Row `row` (from 0): its counts; for an insertion, its metric values into `values`, and
  // true.
  bool Add(const std::vector<std::string>& cells, std::size_t row,
           std::vector<std::optional<double>>& values) {
    const std::string& s = cells.at(static_cast<std::size_t>(status_));
    ++runs_;
    ++by_status_[s];
    const bool ok = s == output::OutcomeName(output::RunOutcome::kCompleted);
    completed_ += ok ? 1 : 0;
    if (exceeded_ >= 0) {
      const std::string& names = cells.at(static_cast<std::size_t>(exceeded_));
      if (!names.empty()) ++outside_;
      std::size_t start = 0;
      while (start < names.size()) {
        const std::size_t end = std::min(names.find(';', start), names.size());
        ++by_limit_[names.substr(start, end - start)];
        start = end + 1;
      }
    }
    // The insertion statistics are over the runs that reached an insertion: completed, and
    // envelope_exceeded (inserted, but outside the envelope: by_status and envelope say how
    // many).
    if (!ok && s != output::OutcomeName(output::RunOutcome::kEnvelopeExceeded)) return false;
    values.resize(metric_columns_.size());
    for (std::size_t m = 0; m < metric_columns_.size(); ++m) {
      const auto col = static_cast<std::size_t>(metric_columns_[m]);
      values[m] = ParseNumber(cells.at(col), row, metric_names_[m]);
    }
    return true;
  }

  const std::vector<std::string>& metric_names() const { return metric_names_; }
  int ellipse_x() const { return ellipse_x_; }
  int ellipse_y() const { return ellipse_y_; }

  // statistics.json from the counts, the summary of each metric and the ellipse.
  nlohmann::json Json(const std::vector<SampleSummary>& summaries,
                      const EllipseOfColumns& ellipse) const {
    nlohmann::json j;
    j["runs"] = runs_;
    j["completed"] = completed_;
    j["failed"] = runs_ - completed_;
    j["by_status"] = by_status_;
    j["insertion_statistics_over"] = {"completed", "envelope_exceeded"};
    // Runs that left the envelope (whatever their status), in all and per limit.
    j["envelope_exceeded"] = {{"runs", outside_}, {"by_limit", by_limit_}};
    nlohmann::json metrics = nlohmann::json::object();
    for (std::size_t m = 0; m < metric_names_.size(); ++m) {
      metrics[metric_names_[m]] = SummaryJson(summaries[m]);
    }
    j["metrics"] = metrics;
    if (const auto& e = ellipse.ellipse) {
      j["error_ellipse_50"] = {{"x", "radius_error_m"},
                               {"y", "speed_error_mps"},
                               {"probability", e->probability},
                               {"scale_sqrt_chi2_2", e->scale},
                               {"centre", {e->centre.x(), e->centre.y()}},
                               {"covariance",
                                {{e->covariance(0, 0), e->covariance(0, 1)},
                                 {e->covariance(1, 0), e->covariance(1, 1)}}},
                               {"semi_major", e->semi_major},
                               {"semi_minor", e->semi_minor},
                               {"orientation_deg", e->orientation_deg},
                               {"points", ellipse.points},
                               {"points_inside", ellipse.inside}};
    } else {
      j["error_ellipse_50"] = nullptr;
    }
    j["method"] = {
        {"sigma", "sample standard deviation, divisor n - 1"},
        {"percentiles", "linear interpolation between closest ranks (Hyndman-Fan type 7)"},
        {"mean_ci95", "mean -+ t(0.975, n-1) sigma / sqrt(n), t from the incomplete beta function"},
        {"sigma_ci95",
         "sigma sqrt((n-1) / chi2(0.975, n-1)) .. sigma sqrt((n-1) / chi2(0.025, n-1))"},
        {"error_ellipse_50",
         "centre the mean; semi-axes sqrt(2 ln 2 lambda_i) of the sample covariance's "
         "eigenvalues; orientation of the major axis from the x axis toward y, in the axes' "
         "own units"}};
    return j;
  }

 private:
  int status_ = -1;
  int exceeded_ = -1;
  std::vector<std::string> metric_names_;
  std::vector<int> metric_columns_;
  int ellipse_x_ = -1, ellipse_y_ = -1;
  int64_t runs_ = 0;
  int64_t completed_ = 0;
  int64_t outside_ = 0;
  std::map<std::string, int64_t> by_status_;
  std::map<std::string, int64_t> by_limit_;
};

}  // namespace

nlohmann::json CampaignStatistics(const RunTable& table) {
  RowCounter counter(table.columns);
  const std::size_t metrics = counter.metric_names().size();
  std::vector<std::vector<double>> samples(metrics);
  std::vector<Eigen::Vector2d> points;
  std::vector<std::optional<double>> values;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    if (!counter.Add(table.rows[i], i, values)) continue;
    for (std::size_t m = 0; m < metrics; ++m) {
      if (values[m]) samples[m].push_back(*values[m]);
    }
    const int x = counter.ellipse_x(), y = counter.ellipse_y();
    if (x >= 0 && y >= 0 && values[static_cast<std::size_t>(x)] &&
        values[static_cast<std::size_t>(y)]) {
      points.emplace_back(*values[static_cast<std::size_t>(x)],
                          *values[static_cast<std::size_t>(y)]);
    }
  }
  std::vector<SampleSummary> summaries;
  for (const auto& v : samples) summaries.push_back(Summarize(v));
  EllipseOfColumns ellipse;
  ellipse.ellipse = FitErrorEllipse(points, 0.5);
  ellipse.points = static_cast<int64_t>(points.size());
  if (ellipse.ellipse) {
    for (const auto& p : points) ellipse.inside += ellipse.ellipse->Contains(p) ? 1 : 0;
  }
  return counter.Json(summaries, ellipse);
}

nlohmann::json CampaignStatisticsOfFile(const std::string& runs_csv) {
  RunTableReader reader(runs_csv);
  RowCounter counter(reader.columns());
  const int metrics = static_cast<int>(counter.metric_names().size());
  // One column more than the metrics, so that a table without any still makes a spill.
  ColumnSpill spill(metrics + 1);
  std::vector<std::string> cells;
  std::vector<std::optional<double>> values;
  while (reader.Next(cells)) {
    if (!counter.Add(cells, static_cast<std::size_t>(reader.rows() - 1), values)) continue;
    values.resize(static_cast<std::size_t>(metrics) + 1);
    values.back() = std::nullopt;
    spill.Append(values);
  }
  std::vector<SampleSummary> summaries = SummarizeColumns(spill);
  summaries.pop_back();
  EllipseOfColumns ellipse;
  if (counter.ellipse_x() >= 0 && counter.ellipse_y() >= 0) {
    ellipse = FitErrorEllipseColumns(spill, counter.ellipse_x(), counter.ellipse_y(), 0.5);
  }
  return counter.Json(summaries, ellipse);
}

}  // namespace rocket6::mc
