#pragma once
// The one look of every figure and of the video overlay (docs/design.md, section 12): each quantity
// keeps its colour, width and dash wherever it appears. Okabe–Ito colours, told apart by dash and
// width as well, so that the figures also read in greyscale.

#include "render/plot.h"

namespace ft::plot::style {

/// The reference trajectory: black, dashed (the paper's convention).
inline SeriesStyle reference() { return {okabe_ito::kBlack, 0.9, Dash::kDashed}; }
/// What the estimator believes: a thin vermillion line drawn over the truth.
inline SeriesStyle estimate() { return {okabe_ito::kVermillion, 0.85, Dash::kSolid}; }
/// What the plant did: a broad, light blue line under the estimate, so that both stay visible
/// where they coincide.
inline SeriesStyle truth() {
  SeriesStyle s{okabe_ito::kBlue, 2.0, Dash::kSolid};
  s.opacity = 0.45;
  return s;
}
/// A sensor's measurements: small grey dots, no line.
inline SeriesStyle measurement() {
  SeriesStyle s{kGrey, 0.0, Dash::kSolid, Marker::kCircle, 1.5};
  s.opacity = 0.8;
  return s;
}
/// A measurement the sensor marked invalid: a reddish-purple cross.
inline SeriesStyle invalidMeasurement() {
  return {okabe_ito::kReddishPurple, 0.0, Dash::kSolid, Marker::kCross, 3.5};
}
/// A controller's command: black, solid.
inline SeriesStyle command() { return {okabe_ito::kBlack, 0.8, Dash::kSolid}; }
/// A constraint or parameter bound: dark grey, dashed.
inline SeriesStyle bound() { return {Colour{0.35, 0.35, 0.35}, 0.8, Dash::kDashed}; }
/// The start of a run: a bluish-green square (the paper's green square).
inline SeriesStyle start() {
  return {okabe_ito::kBluishGreen, 0.0, Dash::kSolid, Marker::kSquare, 5.0};
}
/// A moment worth marking on a time axis (the start of the scoring window): grey, dotted.
inline SeriesStyle event() { return {kGrey, 0.8, Dash::kDotted}; }
/// Headland turns shaded on a time axis.
constexpr Colour kHeadlandFill = okabe_ito::kSkyBlue;
constexpr double kHeadlandOpacity = 0.22;

}  // namespace ft::plot::style
