#pragma once
// The video's 2-D overlay (docs/design.md, section 12), drawn with the figures' Cairo layer
// (render/plot.h) and their styles (render/styles.h) onto the frame: a panel with the time, the
// current tracking error, κ̂ and μ̂, and a strip chart of the tracking error (true and estimated)
// over the last `window_s` seconds. Sizes scale with the frame height (laid out for 720 rows).
// Drawing allocates nothing: the text buffers are members, reused frame after frame.

#include <cairo.h>

#include <string>

#include "render/run_track.h"

namespace ft {

struct OverlayOptions {
  double window_s = 30.0;  ///< span of the strip chart [s], > 0
};

class VideoOverlay {
 public:
  VideoOverlay(int width_px, int height_px, const OverlayOptions& options = {});

  /// Paints the overlay for time t onto `cr`, whose user space is the frame in pixels.
  void draw(cairo_t* cr, const RunTrack& track, const TrackState& now, double t_s);

  /// The strip chart's plot area in pixels (x, y of the top-left corner, width, height).
  void chartArea(double& x, double& y, double& w, double& h) const;

 private:
  void drawPanel(cairo_t* cr, const TrackState& now, double t_s);
  void drawChart(cairo_t* cr, const RunTrack& track, const TrackState& now, double t_s);

  int width_, height_;
  double scale_;  // pixels per layout pixel (720-row layout)
  OverlayOptions options_;
  std::string text_;
};

}  // namespace ft
