#include "viz/map_panel.hpp"

#include "viz/figure_frame.hpp"
#include "viz/map_drawing.hpp"

namespace mapunc::viz {

cv::Mat MapPanel(const std::vector<MapElement>& elements,
                 const std::vector<MapElement>* truth_under, const BevView& view,
                 const std::string& title, bool predicted) {
  BevCanvas canvas(view);
  MapStyle style;
  style.draw_ellipses = predicted;
  style.draw_vertices = predicted;
  style.fade_by_confidence = predicted;
  DrawGrid(canvas);
  if (truth_under) DrawTruthLines(canvas, *truth_under);
  DrawMap(canvas, elements, style);
  DrawEgo(canvas);
  DrawScaleBar(canvas);
  auto legend = MapClassLegend();
  if (predicted) {
    legend.push_back({"1-sigma (b)", {200, 200, 200}, LegendEntry::Mark::kEllipse});
    legend.push_back({"fainter: less sure", {215, 215, 215}});
  }
  if (truth_under) legend.push_back({"ground truth", kTruthGrey});
  legend.push_back({"ego", {60, 60, 60}, LegendEntry::Mark::kBox});
  return FramePanel(canvas, title, legend);
}

}  // namespace mapunc::viz
