#include "engine/io/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

namespace sgf::io {
namespace {

cv::Scalar Bgr(Rgb8 c) { return cv::Scalar(c.b, c.g, c.r); }

ColorImage ToImage(const cv::Mat& bgr) {
    ColorImage out(bgr.cols, bgr.rows);
    for (int y = 0; y < bgr.rows; ++y) {
        for (int x = 0; x < bgr.cols; ++x) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
            out.at(x, y) = Rgb8{p[2], p[1], p[0]};
        }
    }
    return out;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          cv::Scalar color = cv::Scalar(40, 40, 40)) {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

std::string Tick(double v) {
    const double a = std::abs(v);
    if (a != 0.0 && (a >= 1e4 || a < 1e-2)) return fmt::format("{:.1e}", v);
    if (a >= 100) return fmt::format("{:.0f}", v);
    return fmt::format("{:.2f}", v);
}

}  // namespace

ColorImage LinePlot(const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<PlotSeries>& series, int width,
                    int height) {
    cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
    const int left = 70, right = 20, top = 40, bottom = 50;
    const cv::Rect area(left, top, width - left - right, height - top - bottom);
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const PlotSeries& s : series) {
        for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
            if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
            x0 = std::min(x0, s.x[k]), x1 = std::max(x1, s.x[k]);
            y0 = std::min(y0, s.y[k]), y1 = std::max(y1, s.y[k]);
        }
    }
    if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (x1 <= x0) x1 = x0 + 1;
    if (y1 <= y0) y1 = y0 + 1;
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad, y1 += pad;
    const auto px = [&](double x) { return area.x + (x - x0) / (x1 - x0) * area.width; };
    const auto py = [&](double y) {
        return area.y + area.height - (y - y0) / (y1 - y0) * area.height;
    };

    for (int t = 0; t <= 5; ++t) {
        const double fy = y0 + (y1 - y0) * t / 5.0, fx = x0 + (x1 - x0) * t / 5.0;
        const int gy = static_cast<int>(py(fy)), gx = static_cast<int>(px(fx));
        cv::line(img, {area.x, gy}, {area.x + area.width, gy}, cv::Scalar(225, 225, 225), 1);
        cv::line(img, {gx, area.y}, {gx, area.y + area.height}, cv::Scalar(225, 225, 225), 1);
        Text(img, Tick(fy), {4, gy + 4}, 0.4);
        Text(img, Tick(fx), {std::min(gx - 14, width - 42), area.y + area.height + 18}, 0.4);
    }
    cv::rectangle(img, area, cv::Scalar(90, 90, 90), 1);
    for (const PlotSeries& s : series) {
        std::vector<cv::Point> pts;
        for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
            if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
            pts.emplace_back(static_cast<int>(px(s.x[k])), static_cast<int>(py(s.y[k])));
        }
        if (pts.size() == 1) cv::circle(img, pts[0], 3, Bgr(s.color), cv::FILLED);
        if (pts.size() > 1) cv::polylines(img, pts, false, Bgr(s.color), 2, cv::LINE_AA);
    }
    Text(img, title, {left, 20}, 0.6, cv::Scalar(0, 0, 0));
    Text(img, x_label, {area.x + area.width / 2 - 30, height - 12});
    Text(img, y_label, {4, top - 6}, 0.4);
    int ly = top + 18;
    for (const PlotSeries& s : series) {
        const int lx = area.x + area.width - 190;
        cv::line(img, {lx, ly - 4}, {lx + 24, ly - 4}, Bgr(s.color), 3);
        Text(img, s.name, {lx + 30, ly});
        ly += 18;
    }
    return ToImage(img);
}

ColorImage ConfusionMatrixImage(const std::string& title,
                                const std::vector<std::vector<double>>& counts,
                                const std::vector<std::string>& names) {
    const int n = static_cast<int>(names.size()), cell = 26, left = 130, top = 150;
    cv::Mat img(top + n * cell + 20, left + n * cell + 20, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int r = 0; r < n; ++r) {
        double sum = 0;
        for (int c = 0; c < n; ++c)
            sum += counts[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        for (int c = 0; c < n; ++c) {
            const double v =
                sum > 0 ? counts[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] / sum
                        : 0.0;
            const auto shade = static_cast<int>(255 - 215 * v);
            const cv::Rect box(left + c * cell, top + r * cell, cell, cell);
            cv::rectangle(img, box, cv::Scalar(255, shade, shade), cv::FILLED);
            cv::rectangle(img, box, cv::Scalar(220, 220, 220), 1);
            if (v >= 0.005) {
                Text(img, fmt::format("{:.0f}", 100 * v), {box.x + 3, box.y + 17}, 0.35,
                     v > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(30, 30, 30));
            }
        }
        Text(img, names[static_cast<std::size_t>(r)], {4, top + r * cell + 17}, 0.4);
    }
    for (int c = 0; c < n; ++c) {
        // Column names, drawn rotated: render horizontally, then rotate the patch.
        cv::Mat patch(cell, top - 10, CV_8UC3, cv::Scalar(255, 255, 255));
        Text(patch, names[static_cast<std::size_t>(c)], {2, 17}, 0.4);
        cv::Mat rotated;
        cv::rotate(patch, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
        rotated.copyTo(img(cv::Rect(left + c * cell, 5, rotated.cols, rotated.rows)));
    }
    Text(img, title, {4, 20}, 0.5, cv::Scalar(0, 0, 0));
    Text(img, "rows: truth, columns: prediction, % of row", {4, 40}, 0.35);
    return ToImage(img);
}

}  // namespace sgf::io
