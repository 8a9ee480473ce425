#pragma once
// A small 2-D plotting layer on Cairo (docs/design.md, section 12) for the paper's figures and the
// video overlay. A Figure is a retained description (axes, series, text) that one drawing function
// paints onto any Cairo context, so the PNG, the SVG and the PDF of a figure come from the same
// path.
//
// Units: the figure is laid out in millimetres and drawn in points (1 pt = 1/72 in = 25.4/72 mm),
// the user unit of Cairo's PDF and SVG surfaces; a PNG scales points by dpi / 72. Page coordinates
// run from the top-left corner, x right and y down; data coordinates of an axes run y up.
// Text is DejaVu Sans (fonts-dejavu-core), which has the Greek letters κ, μ, δ, β and combining
// accents; strings are UTF-8.

#include <cairo.h>

#include <deque>
#include <string>
#include <vector>

namespace ft::plot {

constexpr double kPointsPerMm = 72.0 / 25.4;
constexpr double kSingleColumnMm = 88.0;   ///< journal single-column width
constexpr double kDoubleColumnMm = 180.0;  ///< journal double-column width
constexpr double kDefaultDpi = 300.0;

inline double mmToPt(double mm) { return mm * kPointsPerMm; }

/// An sRGB colour, each channel in [0, 1].
struct Colour {
  double r = 0.0, g = 0.0, b = 0.0;
};

/// The Okabe–Ito palette (Okabe and Ito 2008), distinguishable under the common colour-vision
/// deficiencies, plus the greys this layer uses.
namespace okabe_ito {
constexpr Colour kBlack{0.0, 0.0, 0.0};
constexpr Colour kOrange{0.902, 0.624, 0.0};
constexpr Colour kSkyBlue{0.337, 0.706, 0.914};
constexpr Colour kBluishGreen{0.0, 0.620, 0.451};
constexpr Colour kYellow{0.941, 0.894, 0.259};
constexpr Colour kBlue{0.0, 0.447, 0.698};
constexpr Colour kVermillion{0.835, 0.369, 0.0};
constexpr Colour kReddishPurple{0.800, 0.475, 0.655};
}  // namespace okabe_ito
constexpr Colour kGrey{0.55, 0.55, 0.55};
constexpr Colour kLightGrey{0.88, 0.88, 0.88};
constexpr Colour kWhite{1.0, 1.0, 1.0};

enum class Dash { kSolid, kDashed, kDotted, kDashDot };
enum class Marker { kNone, kCircle, kSquare, kDiamond, kTriangle, kCross, kPlus };

/// How a series is drawn: a line (width_pt > 0) and/or a marker at every point.
struct SeriesStyle {
  Colour colour;
  double width_pt = 1.0;  ///< line width; 0 draws no line
  Dash dash = Dash::kSolid;
  Marker marker = Marker::kNone;
  double marker_size_pt = 3.0;  ///< full width of the marker
  bool marker_filled = true;
  double opacity = 1.0;  ///< [0, 1]
};

/// One axis's mapping from data values to page points, linear or logarithmic (base 10).
class Scale {
 public:
  Scale() = default;
  /// data_lo maps to pt_lo and data_hi to pt_hi; pt_hi < pt_lo is allowed (a y axis).
  /// Throws std::invalid_argument for an empty or non-finite range, or a log range not above 0.
  Scale(double data_lo, double data_hi, double pt_lo, double pt_hi, bool log = false);

  double toPoint(double v) const;
  double toData(double pt) const;
  double dataLo() const { return data_lo_; }
  double dataHi() const { return data_hi_; }
  bool log() const { return log_; }
  /// Points per data unit (linear scales).
  double pointsPerUnit() const { return (pt_hi_ - pt_lo_) / (data_hi_ - data_lo_); }

 private:
  double data_lo_ = 0.0, data_hi_ = 1.0, pt_lo_ = 0.0, pt_hi_ = 1.0;
  bool log_ = false;
};

/// The "nice" tick step for a range: 1, 2 or 5 times a power of ten, the smallest such step that
/// gives at most `target` intervals over [lo, hi]. Throws std::invalid_argument for target < 1.
double niceStep(double lo, double hi, int target);
/// Multiples of niceStep inside [lo, hi] (end points included within a tolerance of 1e-9 steps);
/// a value within that tolerance of 0 is exactly 0.
std::vector<double> niceTicks(double lo, double hi, int target);
/// The powers of ten inside [lo, hi], lo > 0; if there are fewer than two, 1-2-5 multiples of them.
std::vector<double> logTicks(double lo, double hi);
/// [lo, hi] widened to the nearest multiples of niceStep outside it.
void niceBounds(double& lo, double& hi, int target);
/// A tick label: as many decimals as `step` needs, a true minus sign (U+2212), "0" for zero.
std::string formatTick(double value, double step);

/// A rectangle in page points: x, y of the top-left corner, width, height.
struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
};

enum class HAlign { kLeft, kCenter, kRight };
/// kTop and kMiddle align to the capital height, so that digits and capitals line up.
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

/// Font settings of a text element; DejaVu Sans unless `family` says otherwise.
struct Font {
  double size_pt = 8.0;
  bool bold = false;
  bool italic = false;
  std::string family = "DejaVu Sans";
};

/// Where an axes puts its legend: inside a corner of the plot area, or above it, right-aligned.
enum class LegendPlace { kNone, kUpperLeft, kUpperRight, kLowerLeft, kLowerRight, kAbove };

/// A plot area with its axes, ticks, labels, series and legend. Limits not set are taken from the
/// data, padded by `pad_fraction` of the range on each side.
class Axes {
 public:
  /// The plot area (inside the axis lines), in millimetres from the figure's top-left corner.
  Axes(double left_mm, double top_mm, double width_mm, double height_mm);

  void setXLimits(double lo, double hi) { x_lo_ = lo, x_hi_ = hi, x_fixed_ = true; }
  void setYLimits(double lo, double hi) { y_lo_ = lo, y_hi_ = hi, y_fixed_ = true; }
  void setXLog(bool log) { x_log_ = log; }
  void setYLog(bool log) { y_log_ = log; }
  /// One data unit spans the same length on both axes; the axis with room to spare is widened
  /// about its centre.
  void setEqualAspect(bool equal) { equal_aspect_ = equal; }
  void setPadFraction(double f) { pad_fraction_ = f; }
  void setXLabel(const std::string& s) { x_label_ = s; }
  void setYLabel(const std::string& s) { y_label_ = s; }
  /// A label such as "(a)" at the top-left corner, outside the plot area.
  void setPanelLabel(const std::string& s) { panel_label_ = s; }
  void setXTickLabels(bool show) { x_tick_labels_ = show; }
  /// false: the y ticks without their numbers (a category axis labelled by free text).
  void setYTickLabels(bool show) { y_tick_labels_ = show; }
  void setGrid(bool show) { grid_ = show; }
  void setLegend(LegendPlace place, int columns = 1) { legend_ = place, legend_columns_ = columns; }
  void setTickTarget(int x, int y) { x_tick_target_ = x, y_tick_target_ = y; }

  /// A line and/or markers through (x[i], y[i]); a non-finite value breaks the line there and
  /// draws no marker; a series without a finite point is left out. An empty label leaves the
  /// series out of the legend.
  void series(const std::vector<double>& x, const std::vector<double>& y, const SeriesStyle& style,
              const std::string& label = "");
  /// A horizontal line across the plot area at y.
  void hline(double y, const SeriesStyle& style, const std::string& label = "");
  /// A vertical line across the plot area at x.
  void vline(double x, const SeriesStyle& style, const std::string& label = "");
  /// A shaded band over the full height between x0 and x1; spans sharing a label share one legend
  /// entry.
  void xspan(double x0, double x1, Colour fill, double opacity, const std::string& label = "");

  /// A legend entry without data, for a legend that speaks for several axes.
  void legendEntry(const SeriesStyle& style, const std::string& label);
  /// Text at data coordinates (x, y), offset by (dx_pt, dy_pt) on the page, in `font` and colour.
  void annotate(double x, double y, const std::string& text, HAlign h, VAlign v, double dx_pt = 0.0,
                double dy_pt = 0.0, const Font& font = Font{7.5},
                Colour colour = Colour{0.35, 0.35, 0.35});

  /// The plot area in page points.
  Rect area() const { return area_; }
  /// The resolved mappings (limits from data, padding, equal aspect applied).
  Scale xScale() const;
  Scale yScale() const;
  std::size_t seriesCount() const { return series_.size(); }

  /// Paints the axes; called by Figure::draw.
  void draw(cairo_t* cr) const;

 private:
  struct Series {
    std::vector<double> x, y;
    SeriesStyle style;
    std::string label;
    enum Kind { kData, kHLine, kVLine, kLegendOnly } kind = kData;
  };
  struct Note {
    double x, y;
    std::string text;
    HAlign h;
    VAlign v;
    double dx_pt, dy_pt;
    Font font;
    Colour colour;
  };
  struct Span {
    double x0, x1;
    Colour fill;
    double opacity;
    std::string label;
  };
  void resolveLimits(double& x_lo, double& x_hi, double& y_lo, double& y_hi) const;
  void drawTicks(cairo_t* cr, const Scale& sx, const Scale& sy) const;
  void drawSpans(cairo_t* cr, const Scale& sx) const;
  void drawSeries(cairo_t* cr, const Scale& sx, const Scale& sy) const;
  void drawReferenceLine(cairo_t* cr, const Series& s, const Scale& sx, const Scale& sy) const;
  void drawData(cairo_t* cr, const Series& s, const Scale& sx, const Scale& sy) const;
  void drawFrameAndNotes(cairo_t* cr, const Scale& sx, const Scale& sy) const;
  void drawLegend(cairo_t* cr) const;

  Rect area_;
  double x_lo_ = 0.0, x_hi_ = 1.0, y_lo_ = 0.0, y_hi_ = 1.0;
  bool x_fixed_ = false, y_fixed_ = false, x_log_ = false, y_log_ = false;
  bool equal_aspect_ = false, x_tick_labels_ = true, y_tick_labels_ = true, grid_ = true;
  double pad_fraction_ = 0.05;
  int x_tick_target_ = 6, y_tick_target_ = 5;
  std::string x_label_, y_label_, panel_label_;
  LegendPlace legend_ = LegendPlace::kNone;
  int legend_columns_ = 1;
  std::vector<Series> series_;
  std::vector<Span> spans_;
  std::vector<Note> notes_;
};

/// A text element placed on the page in millimetres.
struct TextItem {
  double x_mm = 0.0, y_mm = 0.0;
  std::string text;
  Font font;
  HAlign halign = HAlign::kLeft;
  VAlign valign = VAlign::kBaseline;
  Colour colour;
};

/// A straight line on the page in millimetres (table rules, separators).
struct RuleItem {
  double x0_mm = 0.0, y0_mm = 0.0, x1_mm = 0.0, y1_mm = 0.0;
  double width_pt = 0.6;
  Colour colour;
};

/// A figure of a given physical size holding axes and free text; drawn once per output surface.
class Figure {
 public:
  Figure(double width_mm, double height_mm);

  /// A new axes with its plot area in millimetres; the reference stays valid while the figure
  /// lives (axes are never removed).
  Axes& addAxes(double left_mm, double top_mm, double width_mm, double height_mm);
  void addText(const TextItem& t) { texts_.push_back(t); }
  void addRule(const RuleItem& r) { rules_.push_back(r); }

  double widthMm() const { return width_mm_; }
  double heightMm() const { return height_mm_; }
  /// The PNG's size in pixels at `dpi`: the physical size rounded to whole pixels.
  int pixelWidth(double dpi) const;
  int pixelHeight(double dpi) const;

  /// The one drawing path: paints the whole figure, white background included, in points.
  void draw(cairo_t* cr) const;

  /// Writes PATH.png (at dpi), PATH.svg and PATH.pdf; `title` goes into the PDF's metadata.
  /// Throws std::runtime_error naming the file on a Cairo failure.
  void save(const std::string& path_without_extension, double dpi = kDefaultDpi,
            const std::string& title = "") const;
  void writePng(const std::string& path, double dpi = kDefaultDpi) const;
  void writeSvg(const std::string& path) const;
  void writePdf(const std::string& path, const std::string& title = "") const;

 private:
  double width_mm_, height_mm_;
  std::deque<Axes> axes_;  // a deque: addAxes never moves the axes handed out before
  std::vector<TextItem> texts_;
  std::vector<RuleItem> rules_;
};

/// Sets the font of `cr` to `f`, unhinted so that every surface lays text out identically.
void setFont(cairo_t* cr, const Font& f);
/// Draws UTF-8 text at (x, y) in the current user space with the current font and source; the
/// text is rotated by angle_rad about (x, y) (counter-clockwise on the page for negative angles).
void drawText(cairo_t* cr, double x, double y, const std::string& text, HAlign h, VAlign v,
              double angle_rad = 0.0);
/// The advance width of text in the current font.
double textWidth(cairo_t* cr, const std::string& text);

}  // namespace ft::plot
