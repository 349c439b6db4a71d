// A table of numbers too long to hold in memory (a campaign's insertion errors, one row per
// run): kept on an unnamed temporary file and summarized in passes over it, with exactly the
// bits of the in-memory statistics (mc::Summarize, mc::FitErrorEllipse).
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "mc/statistics.hpp"

namespace rocket6::mc {

/// Rows of `columns` numbers, each number present or absent. Memory: a buffer of fixed size,
/// whatever the number of rows.
class ColumnSpill {
 public:
  explicit ColumnSpill(int columns);  ///< 1 .. 63 columns; throws when no temporary file
  ColumnSpill(const ColumnSpill&) = delete;
  ColumnSpill& operator=(const ColumnSpill&) = delete;

  void Append(const std::vector<std::optional<double>>& row);
  int64_t rows() const { return rows_; }
  int columns() const { return columns_; }

  /// Calls f(values, present) for every row in order: values[c] is valid when bit c of
  /// present is set.
  void Scan(const std::function<void(const double* values, uint64_t present)>& f) const;

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  int columns_;
  int64_t rows_ = 0;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::vector<double> record_;
};

/// Summarize of each column's present values, in row order: 2 passes for the moments, 8 for
/// the order statistics (a radix selection on the bits of the values, 8 bits a pass).
std::vector<SampleSummary> SummarizeColumns(const ColumnSpill& spill);

/// FitErrorEllipse of the points (column x, column y) of the rows where both are present,
/// and how many of those lie inside it (3 passes).
struct EllipseOfColumns {
  std::optional<ErrorEllipse> ellipse;
  int64_t points = 0;
  int64_t inside = 0;
};
EllipseOfColumns FitErrorEllipseColumns(const ColumnSpill& spill, int x, int y, double probability);

}  // namespace rocket6::mc
