#pragma once
/// Small charts written as PNG (OpenCV stays in plot.cpp): line plots of training curves and
/// timings, and confusion matrices.

#include <string>
#include <vector>

#include "engine/core/image.h"

namespace sgf::io {

/// One curve of a line plot.
struct PlotSeries {
    std::string name;
    std::vector<double> x;
    std::vector<double> y;
    Rgb8 color{31, 119, 180};
};

/// Draws the series on shared axes with ticks, labels and a legend.
ColorImage LinePlot(const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<PlotSeries>& series,
                    int width = 900, int height = 520);

/// A row-normalised confusion matrix (rows: truth, columns: prediction) with class names.
ColorImage ConfusionMatrixImage(const std::string& title,
                                const std::vector<std::vector<double>>& counts,
                                const std::vector<std::string>& names);

}  // namespace sgf::io
