// Order statistics of measured values (latencies, errors) for reports and benchmarks.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace qs {

// The q-quantile (0..1) of sorted values, linearly interpolated; 0 for none.
inline double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<size_t>(pos);
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

// The q-quantile (0..1) of values in any order (sorts a copy); 0 for none.
inline double quantile_of(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return quantile(values, q);
}
inline double median_of(std::vector<double> values) { return quantile_of(std::move(values), 0.5); }

// Values collected one by one, summarised at the end.
class Samples {
 public:
  void add(double v) {
    values_.push_back(v);
    sorted_ = false;
  }
  size_t size() const { return values_.size(); }
  double quantile(double q) const {
    sort();
    return qs::quantile(values_, q);
  }
  double max() const {
    sort();
    return values_.empty() ? 0 : values_.back();
  }
  double mean() const {
    double sum = 0;
    for (double v : values_) sum += v;
    return values_.empty() ? 0 : sum / static_cast<double>(values_.size());
  }

 private:
  void sort() const {
    if (!sorted_) std::sort(values_.begin(), values_.end());
    sorted_ = true;
  }
  mutable std::vector<double> values_;
  mutable bool sorted_ = true;
};

}  // namespace qs
