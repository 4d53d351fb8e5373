// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// The Pareto chart of a strip: every method's error against its median time,
// the front of methods no other beats on both, as SVG; beside it, when some
// supersampling pattern was measured at several counts, its error against
// samples per pixel.

#include "mip/strip/strip_report.h"
#include "strip/format_number.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

namespace mip {

std::vector<size_t> pareto_front(const StripResult& r)
{
    std::vector<size_t> order(r.bands.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return r.bands[a].ms < r.bands[b].ms || (r.bands[a].ms == r.bands[b].ms && r.bands[a].rmse < r.bands[b].rmse);
    });
    std::vector<size_t> front;
    double best = INFINITY;
    for (size_t i : order)
        if (r.bands[i].rmse < best) {
            front.push_back(i);
            best = r.bands[i].rmse;
        }
    return front;
}

namespace {

constexpr double panel_width = 720, panel_height = 460;

// A log-log chart's frame: decades [xmin, xmax] x [ymin, ymax] (log10 units)
// in a panel_width x panel_height panel, the title, a grid line and tick at
// every power of ten, the box and the axis labels.
struct LogPanel {
    double xmin, xmax, ymin, ymax;
    static constexpr double left = 80, right = 30, top = 40, bottom = 60;
    static constexpr double W = panel_width, H = panel_height;

    double px(double v) const { return left + (v - xmin) / (xmax - xmin) * (W - left - right); }
    double py(double v) const { return top + (ymax - v) / (ymax - ymin) * (H - top - bottom); }

    std::string frame(const std::string& title, const char* x_label) const
    {
        std::string s;
        char buf[512];
        std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"24\" font-size=\"14\">%s</text>\n", left, title.c_str());
        s += buf;
        for (double d = xmin; d <= xmax + 1e-9; d += 1) {
            std::snprintf(buf, sizeof buf,
                          "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#ddd\"/>"
                          "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%g</text>\n",
                          px(d), top, px(d), H - bottom, px(d), H - bottom + 16, std::pow(10.0, d));
            s += buf;
        }
        for (double d = ymin; d <= ymax + 1e-9; d += 1) {
            std::snprintf(buf, sizeof buf,
                          "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                          "<text x=\"%g\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n",
                          left, py(d), W - right, py(d), left - 6, py(d) + 4, int(d));
            s += buf;
        }
        std::snprintf(buf, sizeof buf,
                      "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n"
                      "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%s</text>\n"
                      "<text x=\"18\" y=\"%g\" text-anchor=\"middle\" transform=\"rotate(-90 18 %g)\">rmse, linear "
                      "light (log)</text>\n",
                      left, top, W - left - right, H - top - bottom, (left + W - right) / 2, H - 18, x_label,
                      (top + H - bottom) / 2, (top + H - bottom) / 2);
        return s + buf;
    }
};

double log_error(double e) { return std::log10(std::max(e, 1e-9)); }

// Each pattern's rmse against its samples per pixel, log-log, a polyline per
// pattern, with dashed guides of slope -1/2 and -3/4 through the first
// pattern's first point.
std::string convergence_panel(const StripResult& r)
{
    double nmax = 1, ymin = INFINITY, ymax = -INFINITY;
    for (const ConvergenceSeries& c : r.convergence)
        for (const ConvergencePoint& p : c.points) {
            nmax = std::max(nmax, double(p.samples));
            ymin = std::min(ymin, log_error(p.rmse));
            ymax = std::max(ymax, log_error(p.rmse));
        }
    ymin = std::floor(ymin);
    const LogPanel panel{0, std::max(1.0, std::ceil(std::log10(nmax))), ymin, std::max(std::ceil(ymax), ymin + 1)};
    const auto px = [&](double n) { return panel.px(std::log10(n)); };
    const auto py = [&](double v) { return panel.py(v); };
    const auto ly = log_error;
    constexpr double W = LogPanel::W, H = LogPanel::H, right = LogPanel::right, top = LogPanel::top;
    std::string s = panel.frame("texstrip " + r.scene + ": error against " + r.reference + " vs samples per pixel",
                                "samples per pixel (log)");
    char buf[512];
    const ConvergencePoint& first = r.convergence.front().points.front();
    for (const double slope : {-0.5, -0.75}) {
        const double y0 = ly(first.rmse), y1 = y0 + slope * (std::log10(nmax) - std::log10(first.samples));
        std::snprintf(buf, sizeof buf,
                      "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\" "
                      "stroke-dasharray=\"4 4\"/>\n",
                      px(first.samples), py(y0), px(nmax), py(y1));
        s += buf;
    }
    constexpr const char* colours[] = {"#236", "#c33", "#393"};
    double legend = top + 16;
    for (size_t i = 0; i < r.convergence.size(); ++i) {
        const ConvergenceSeries& c = r.convergence[i];
        const char* colour = colours[i % 3];
        std::string points;
        for (const ConvergencePoint& p : c.points) {
            std::snprintf(buf, sizeof buf, "%.1f,%.1f ", px(p.samples), py(ly(p.rmse)));
            points += buf;
        }
        s += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"2\" points=\"" +
             points + "\"/>\n";
        for (const ConvergencePoint& p : c.points) {
            std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                          px(p.samples), py(ly(p.rmse)), colour);
            s += buf;
        }
        const std::string slope = c.slope ? detail::format_number("%.2f", *c.slope) : std::string("-");
        std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%.1f\" fill=\"%s\">%sN: slope %s</text>\n",
                      W - right - 150, legend, colour, c.pattern.c_str(), slope.c_str());
        s += buf;
        legend += 16;
    }
    s += "<text x=\"" + detail::format_number("%g", W - right) + "\" y=\"" + detail::format_number("%g", H - 4) +
         "\" text-anchor=\"end\" fill=\"#999\">dashed: slopes -1/2 and -3/4 (N^-1/2, N^-3/4)</text>\n";
    return s;
}

// The document's start: its size and a white background.
std::string svg_start(double width, double height)
{
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" viewBox=\"0 0 %g %g\" "
                  "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                  width, height, width, height);
    return buf;
}

}  // namespace

std::string strip_plot_svg(const StripResult& r)
{
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    const auto lx = [](double ms) { return std::log10(std::max(ms, 1e-3)); };
    const auto ly = log_error;
    for (const StripBand& b : r.bands) {
        xmin = std::min(xmin, lx(b.runs ? b.ms_min : b.ms));
        xmax = std::max(xmax, lx(b.runs ? b.ms_max : b.ms));
        ymin = std::min(ymin, ly(b.rmse));
        ymax = std::max(ymax, ly(b.rmse));
    }
    if (r.bands.empty())
        xmin = ymin = 0, xmax = ymax = 1;
    xmin = std::floor(xmin), ymin = std::floor(ymin);
    const LogPanel panel{xmin, std::max(std::ceil(xmax), xmin + 1), ymin, std::max(std::ceil(ymax), ymin + 1)};
    const auto px = [&](double v) { return panel.px(v); };
    const auto py = [&](double v) { return panel.py(v); };
    constexpr double W = LogPanel::W, H = LogPanel::H, right = LogPanel::right;
    std::string s = svg_start(r.convergence.empty() ? W : 2 * W, H);
    s += panel.frame("texstrip " + r.scene + ": error against " + r.reference + " vs render time",
                     "median render time of the band (ms, log)");
    char buf[512];
    std::string points;
    for (size_t i : pareto_front(r)) {
        std::snprintf(buf, sizeof buf, "%.1f,%.1f ", px(lx(r.bands[i].ms)), py(ly(r.bands[i].rmse)));
        points += buf;
    }
    s += "<polyline fill=\"none\" stroke=\"#c33\" stroke-width=\"2\" points=\"" + points + "\"/>\n";
    // Each method's spread: a bar from its fastest to its slowest run.
    for (const StripBand& b : r.bands) {
        if (b.runs < 2)
            continue;
        std::snprintf(buf, sizeof buf,
                      "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#89a\" stroke-width=\"3\"/>\n",
                      px(lx(b.ms_min)), py(ly(b.rmse)), px(lx(b.ms_max)), py(ly(b.rmse)));
        s += buf;
    }
    for (const StripBand& b : r.bands) {
        std::snprintf(buf, sizeof buf,
                      "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"#236\"/>"
                      "<text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                      px(lx(b.ms)), py(ly(b.rmse)), px(lx(b.ms)) + 6, py(ly(b.rmse)) - 6, b.name.c_str());
        s += buf;
    }
    s += "<text x=\"" + detail::format_number("%g", W - right) + "\" y=\"" + detail::format_number("%g", H - 4) +
         "\" text-anchor=\"end\" fill=\"#c33\">red: Pareto front of the median times (nothing else is both faster and "
         "more accurate); grey bars: fastest to slowest run</text>\n";
    if (!r.convergence.empty())
        s += "<g transform=\"translate(" + detail::format_number("%g", W) + ",0)\">\n" + convergence_panel(r) +
             "</g>\n";
    s += "</svg>\n";
    return s;
}

}  // namespace mip
