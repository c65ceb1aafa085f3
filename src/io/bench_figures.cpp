// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/io/bench_figures.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "gvdtg/common/error.hpp"
#include "io/internal/figure_canvas.hpp"

namespace gvdtg::io {
namespace {

// tab10 colours as BGR.
const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Mat toMat(const RgbImage& img) {
  const cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr_img;
  cv::cvtColor(rgb, bgr_img, cv::COLOR_RGB2BGR);
  return bgr_img;
}

void putCentred(cv::Mat& img, const std::string& text, cv::Point centre, double scale, int thickness = 1) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, kFont, scale, thickness, &base);
  cv::putText(img, text, {centre.x - sz.width / 2, centre.y + sz.height / 2}, kFont, scale, kBlack, thickness,
              cv::LINE_AA);
}

// A "nice" tick step giving about `target` ticks over [0, span].
double tickStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-9))));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10.0 * mag;
}

std::string fmtTick(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::fabs(v - std::round(v)) < 1e-9 ? "%.0f" : "%.1f", v);
  return buf;
}

void drawCoveragePanel(cv::Mat& img, cv::Rect area, const CoveragePanel& panel,
                       const std::map<std::string, int>& colour_of) {
  const int left = 58, right = 14, top = 30, bottom = 42;
  const cv::Rect plot(area.x + left, area.y + top, area.width - left - right, area.height - top - bottom);
  double t_end = panel.time_limit_s;
  for (const CoverageSeries& s : panel.series) {
    for (const CoverageCurve& c : s.curves) {
      if (!c.empty()) t_end = std::max(t_end, c.back().first);
    }
  }
  if (!(t_end > 0.0)) t_end = 1.0;
  auto px = [&](double t, double cov) {
    return cv::Point2d(plot.x + t / t_end * plot.width, plot.y + plot.height - std::clamp(cov, 0.0, 1.0) * plot.height);
  };
  constexpr int kShift = 4;
  auto fixed = [](cv::Point2d p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };
  // Grid and axes.
  const cv::Scalar grid(225, 225, 225);
  for (int k = 0; k <= 4; ++k) {
    const double cov = 0.25 * k;
    const cv::Point2d a = px(0, cov), b = px(t_end, cov);
    cv::line(img, a, b, grid, 1);
    const std::string label = std::to_string(25 * k) + "%";
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, kFont, 0.4, 1, &base);
    cv::putText(img, label, {plot.x - sz.width - 5, static_cast<int>(a.y) + sz.height / 2}, kFont, 0.4, kBlack, 1,
                cv::LINE_AA);
  }
  const double step = tickStep(t_end, 5);
  for (double t = 0.0; t <= t_end + 1e-9; t += step) {
    const cv::Point2d a = px(t, 0.0);
    cv::line(img, a, px(t, 1.0), grid, 1);
    putCentred(img, fmtTick(t), {static_cast<int>(a.x), plot.y + plot.height + 12}, 0.4);
  }
  cv::line(img, px(0, 0.95), px(t_end, 0.95), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);  // the success target
  if (panel.time_limit_s > 0.0 && panel.time_limit_s < t_end) {
    cv::line(img, px(panel.time_limit_s, 0), px(panel.time_limit_s, 1), cv::Scalar(120, 120, 200), 1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, kBlack, 1);
  putCentred(img, "time (s)", {plot.x + plot.width / 2, plot.y + plot.height + 30}, 0.45);
  char title[160];
  std::snprintf(title, sizeof title, "%s (limit %.0f s)", panel.map.c_str(), panel.time_limit_s);
  putCentred(img, title, {plot.x + plot.width / 2, area.y + 14}, 0.55, 1);

  // Bands first (translucent), then the mean lines on top.
  const double band_step = std::max(1.0, t_end / 400.0);
  std::vector<std::pair<int, CoverageBand>> bands;
  for (const CoverageSeries& s : panel.series) {
    bands.emplace_back(colour_of.at(s.planner), coverageBand(s.curves, t_end, band_step));
  }
  for (const auto& [colour, band] : bands) {
    if (band.t.size() < 2) continue;
    std::vector<cv::Point> poly;
    for (std::size_t i = 0; i < band.t.size(); ++i) poly.push_back(fixed(px(band.t[i], band.max[i])));
    for (std::size_t i = band.t.size(); i-- > 0;) poly.push_back(fixed(px(band.t[i], band.min[i])));
    cv::Mat overlay = img.clone();
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, kPalette[colour % kPaletteSize], cv::LINE_AA,
                 kShift);
    cv::addWeighted(overlay, 0.22, img, 0.78, 0.0, img);
  }
  for (const auto& [colour, band] : bands) {
    for (std::size_t i = 1; i < band.t.size(); ++i) {
      cv::line(img, fixed(px(band.t[i - 1], band.mean[i - 1])), fixed(px(band.t[i], band.mean[i])),
               kPalette[colour % kPaletteSize], 2, cv::LINE_AA, kShift);
    }
  }
}

}  // namespace

CoverageBand coverageBand(const std::vector<CoverageCurve>& curves, double t_end_s, double step_s) {
  if (!(step_s > 0.0) || !std::isfinite(step_s)) {
    throw InvalidParamsError("coverageBand(): step_s " + std::to_string(step_s) + " must be > 0");
  }
  if (!(t_end_s >= 0.0) || !std::isfinite(t_end_s)) {
    throw InvalidParamsError("coverageBand(): t_end_s " + std::to_string(t_end_s) + " must be ≥ 0");
  }
  CoverageBand band;
  std::vector<const CoverageCurve*> used;
  for (const CoverageCurve& c : curves) {
    if (!c.empty()) used.push_back(&c);
  }
  if (used.empty()) return band;
  const auto n = static_cast<std::size_t>(std::floor(t_end_s / step_s + 1e-9));
  for (std::size_t k = 0; k <= n; ++k) band.t.push_back(static_cast<double>(k) * step_s);
  if (band.t.back() < t_end_s - 1e-9) band.t.push_back(t_end_s);
  band.mean.assign(band.t.size(), 0.0);
  band.min.assign(band.t.size(), 1e300);
  band.max.assign(band.t.size(), -1e300);
  for (const CoverageCurve* c : used) {
    std::size_t j = 0;  // last sample with time ≤ t
    for (std::size_t k = 0; k < band.t.size(); ++k) {
      while (j + 1 < c->size() && (*c)[j + 1].first <= band.t[k] + 1e-9) ++j;
      const double v = (*c)[j].second;
      band.mean[k] += v;
      band.min[k] = std::min(band.min[k], v);
      band.max[k] = std::max(band.max[k], v);
    }
  }
  for (double& m : band.mean) m /= static_cast<double>(used.size());
  return band;
}

RgbImage renderCoverageFigure(const std::vector<CoveragePanel>& panels) {
  std::map<std::string, int> colour_of;
  std::vector<std::string> planners;
  for (const CoveragePanel& p : panels) {
    for (const CoverageSeries& s : p.series) {
      if (colour_of.emplace(s.planner, static_cast<int>(planners.size())).second) planners.push_back(s.planner);
    }
  }
  const int panel_w = 480, panel_h = 340, legend_h = 36;
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int cols = std::min(n, 4);
  const int rows = (n + cols - 1) / cols;
  cv::Mat img(rows * panel_h + legend_h, cols * panel_w, CV_8UC3, kWhite);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    drawCoveragePanel(img, cv::Rect(c * panel_w, r * panel_h, panel_w, panel_h), panels[i], colour_of);
  }
  // Legend: one swatch per planner, centred under the panels.
  int total_w = 0;
  std::vector<int> widths;
  for (const std::string& p : planners) {
    int base = 0;
    widths.push_back(28 + cv::getTextSize(p, kFont, 0.5, 1, &base).width + 24);
    total_w += widths.back();
  }
  int x = std::max(4, (img.cols - total_w) / 2);
  const int y = rows * panel_h + legend_h / 2;
  for (std::size_t i = 0; i < planners.size(); ++i) {
    cv::line(img, {x, y}, {x + 22, y}, kPalette[i % kPaletteSize], 3, cv::LINE_AA);
    cv::putText(img, planners[i], {x + 28, y + 5}, kFont, 0.5, kBlack, 1, cv::LINE_AA);
    x += widths[i];
  }
  return internal::toRgbImage(img);
}

RgbImage renderRatioFigure(const std::vector<RatioSeries>& series, const std::string& title) {
  const int w = 900, h = 520, left = 70, right = 20, top = 40, bottom = 70;
  cv::Mat img(h, w, CV_8UC3, kWhite);
  const cv::Rect plot(left, top, w - left - right, h - top - bottom);
  double lo = 0.9, hi = 1.1;
  std::size_t n_max = 1;
  for (const RatioSeries& s : series) {
    for (double r : s.ratios) {
      if (r > 0.0) lo = std::min(lo, r), hi = std::max(hi, r);
    }
    n_max = std::max(n_max, s.ratios.size());
  }
  lo /= 1.1;
  hi *= 1.1;
  auto py = [&](double r) {
    return plot.y + plot.height * (std::log(hi) - std::log(r)) / (std::log(hi) - std::log(lo));
  };
  auto px = [&](std::size_t k) {
    return plot.x + (n_max > 1 ? static_cast<double>(k) / static_cast<double>(n_max - 1) : 0.5) * plot.width;
  };
  for (double r : {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0}) {
    if (r < lo || r > hi) continue;
    const int y = static_cast<int>(std::lround(py(r)));
    cv::line(img, {plot.x, y}, {plot.x + plot.width, y}, r == 1.0 ? kBlack : cv::Scalar(225, 225, 225), 1);
    char label[16];
    std::snprintf(label, sizeof label, "%.2f", r);
    cv::putText(img, label, {8, y + 5}, kFont, 0.45, kBlack, 1, cv::LINE_AA);
  }
  const int y_win = static_cast<int>(std::lround(py(0.97)));
  for (int x = plot.x; x < plot.x + plot.width; x += 12) cv::line(img, {x, y_win}, {x + 6, y_win}, {120, 120, 120}, 1);
  cv::rectangle(img, plot, kBlack, 1);
  for (std::size_t i = 0; i < series.size(); ++i) {
    std::vector<double> r;
    for (double v : series[i].ratios) {
      if (v > 0.0) r.push_back(v);
    }
    std::sort(r.begin(), r.end());
    const cv::Scalar col = kPalette[i % kPaletteSize];
    for (std::size_t k = 0; k < r.size(); ++k) {
      const cv::Point p(static_cast<int>(std::lround(px(k))), static_cast<int>(std::lround(py(r[k]))));
      if (k > 0) {
        cv::line(img, {static_cast<int>(std::lround(px(k - 1))), static_cast<int>(std::lround(py(r[k - 1])))}, p, col,
                 2, cv::LINE_AA);
      }
      cv::circle(img, p, 3, col, cv::FILLED, cv::LINE_AA);
    }
    cv::putText(img, series[i].planner, {plot.x + 10 + 200 * static_cast<int>(i), h - 20}, kFont, 0.5, col, 1,
                cv::LINE_AA);
  }
  putCentred(img, title, {w / 2, 18}, 0.55);
  putCentred(img, "maps, sorted by ratio (dashed: 0.97, a win below it)", {w / 2, h - 48}, 0.45);
  return internal::toRgbImage(img);
}

RgbImage renderTrajectoryGrid(const std::vector<std::string>& row_labels, const std::vector<std::string>& col_labels,
                              const std::vector<std::vector<TrajectoryCell>>& cells, const std::string& title,
                              int panel_px) {
  if (panel_px < 32)
    throw InvalidParamsError("renderTrajectoryGrid(): panel_px " + std::to_string(panel_px) + " must be ≥ 32");
  if (cells.size() != row_labels.size()) {
    throw InvalidParamsError("renderTrajectoryGrid(): " + std::to_string(cells.size()) + " rows of cells for " +
                             std::to_string(row_labels.size()) + " row labels");
  }
  for (const auto& row : cells) {
    if (row.size() != col_labels.size()) {
      throw InvalidParamsError("renderTrajectoryGrid(): a row has " + std::to_string(row.size()) + " cells for " +
                               std::to_string(col_labels.size()) + " column labels");
    }
  }
  const int gap = 8, title_h = 34, header_h = 26;
  int label_w = 80;  // wide enough for the longest map name
  for (const std::string& l : row_labels) {
    int base = 0;
    label_w = std::max(label_w, cv::getTextSize(l, kFont, 0.6, 1, &base).width + 16);
  }
  const int rows = static_cast<int>(row_labels.size()), cols = static_cast<int>(col_labels.size());
  cv::Mat img(title_h + header_h + rows * (panel_px + gap) + gap, label_w + cols * (panel_px + gap) + gap, CV_8UC3,
              kWhite);
  {
    int base = 0;
    const int w = cv::getTextSize(title, kFont, 0.6, 1, &base).width;
    putCentred(img, title, {img.cols / 2, title_h / 2}, std::min(0.6, 0.6 * (img.cols - 8) / std::max(1, w)));
  }
  FigureOptions opts;
  opts.min_size_px = panel_px;
  opts.colour_bar = false;
  for (int c = 0; c < cols; ++c) {
    putCentred(img, col_labels[static_cast<std::size_t>(c)],
               {label_w + gap + c * (panel_px + gap) + panel_px / 2, title_h + header_h / 2}, 0.55);
  }
  for (int r = 0; r < rows; ++r) {
    const int y0 = title_h + header_h + r * (panel_px + gap);
    putCentred(img, row_labels[static_cast<std::size_t>(r)], {label_w / 2, y0 + panel_px / 2}, 0.6);
    for (int c = 0; c < cols; ++c) {
      const int x0 = label_w + gap + c * (panel_px + gap);
      const cv::Rect slot(x0, y0, panel_px, panel_px);
      const TrajectoryCell& cell = cells[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      if (cell.ground_truth == nullptr || cell.ground_truth->empty()) {
        cv::rectangle(img, slot, cv::Scalar(200, 200, 200), 1);
        putCentred(img, "no run", {x0 + panel_px / 2, y0 + panel_px / 2}, 0.5);
        continue;
      }
      const cv::Mat fig = toMat(renderTrajectoryFigure(*cell.ground_truth, OccupancyGrid(), cell.trajectory, opts));
      const double s = std::min(static_cast<double>(panel_px) / fig.cols, static_cast<double>(panel_px) / fig.rows);
      cv::Mat fitted;
      cv::resize(fig, fitted,
                 cv::Size(std::max(1, static_cast<int>(fig.cols * s)), std::max(1, static_cast<int>(fig.rows * s))), 0,
                 0, cv::INTER_AREA);
      fitted.copyTo(img(
          cv::Rect(x0 + (panel_px - fitted.cols) / 2, y0 + (panel_px - fitted.rows) / 2, fitted.cols, fitted.rows)));
    }
  }
  return internal::toRgbImage(img);
}

}  // namespace gvdtg::io
