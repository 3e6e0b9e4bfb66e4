#include "scene_svg.hpp"

#include <cmath>
#include <sstream>

namespace cooperrisk::tools {
namespace {

const char* class_colour(msg::ObjectClass c) {
  switch (c) {
    case msg::ObjectClass::kTruck:
      return "#8d6e63";
    case msg::ObjectClass::kBus:
      return "#f9a825";
    case msg::ObjectClass::kPedestrian:
      return "#2e7d32";
    case msg::ObjectClass::kCyclist:
      return "#6a1b9a";
    case msg::ObjectClass::kMotorcycle:
      return "#00838f";
    default:
      return "#546e7a";
  }
}

}  // namespace

std::string scene_svg(const map::LaneGraph& graph,
                      const std::vector<msg::GroundTruthObject>& objects,
                      const std::vector<sim::AgentState>& agents, double half, double ppm,
                      const std::string& title, const std::vector<msg::Box3>& outlines) {
  const double size = 2 * half * ppm;
  // Map (x east, y north) to SVG (x right, y down).
  auto px = [&](double x) { return (x + half) * ppm; };
  auto py = [&](double y) { return (half - y) * ppm; };
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\"" << size + 24
    << "\" viewBox=\"0 0 " << size << " " << size + 24
    << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>\n";
  for (const map::Lane& lane : graph.lanes()) {
    s << "<polyline fill=\"none\" stroke=\"#cfd8dc\" stroke-width=\"" << lane.width_m * ppm
      << "\" points=\"";
    for (const auto& p : lane.centre.points()) s << px(p.x_m) << "," << py(p.y_m) << " ";
    s << "\"/>\n";
  }
  for (const map::Lane& lane : graph.lanes()) {
    s << "<polyline fill=\"none\" stroke=\"#90a4ae\" stroke-width=\"0.6\" stroke-dasharray=\"3 3\" "
         "points=\"";
    for (const auto& p : lane.centre.points()) s << px(p.x_m) << "," << py(p.y_m) << " ";
    s << "\"/>\n";
  }
  for (const map::Crosswalk& cw : graph.crosswalks()) {
    s << "<polyline fill=\"none\" stroke=\"#ffffff\" stroke-opacity=\"0.8\" stroke-dasharray=\"2 "
         "2\" stroke-width=\""
      << cw.width_m * ppm << "\" points=\"";
    for (const auto& p : cw.centre.points()) s << px(p.x_m) << "," << py(p.y_m) << " ";
    s << "\"/>\n";
  }
  for (const map::Occluder& o : graph.occluders()) {
    s << "<polygon fill=\"#78909c\" fill-opacity=\"" << std::min(0.9, 0.3 + o.height_m / 40.0)
      << "\" points=\"";
    for (const auto& p : o.polygon) s << px(p.x_m) << "," << py(p.y_m) << " ";
    s << "\"><title>occluder " << o.id << ", " << o.height_m << " m</title></polygon>\n";
  }
  for (const msg::GroundTruthObject& o : objects) {
    const msg::Box3& b = o.box;
    const bool agent = !o.agent_id.empty();
    s << "<rect x=\"" << -b.length_m / 2 * ppm << "\" y=\"" << -b.width_m / 2 * ppm << "\" width=\""
      << b.length_m * ppm << "\" height=\"" << b.width_m * ppm << "\" fill=\""
      << (agent ? "#d32f2f" : class_colour(o.object_class)) << "\" transform=\"translate("
      << px(b.x_m) << "," << py(b.y_m) << ") rotate(" << -b.yaw_rad * 180.0 / M_PI << ")\"><title>"
      << o.object_id << (agent ? " " + o.agent_id : "") << "</title></rect>\n";
  }
  for (const msg::Box3& b : outlines) {
    s << "<rect x=\"" << -b.length_m / 2 * ppm << "\" y=\"" << -b.width_m / 2 * ppm << "\" width=\""
      << b.length_m * ppm << "\" height=\"" << b.width_m * ppm
      << "\" fill=\"none\" stroke=\"#1565c0\" stroke-width=\"1.5\" transform=\"translate("
      << px(b.x_m) << "," << py(b.y_m) << ") rotate(" << -b.yaw_rad * 180.0 / M_PI
      << ")\"><title>fused track</title></rect>\n";
  }
  for (const sim::AgentState& a : agents) {
    const double x = px(a.pose.x_m), y = py(a.pose.y_m);
    if (a.kind == sim::AgentKind::kRsu) {
      s << "<polygon fill=\"#1565c0\" points=\"" << x << "," << y - 6 << " " << x - 5 << ","
        << y + 4 << " " << x + 5 << "," << y + 4 << "\"/>\n";
    }
    s << "<text x=\"" << x + 6 << "\" y=\"" << y - 6
      << "\" font-family=\"sans-serif\" font-size=\"11\" fill=\""
      << (a.kind == sim::AgentKind::kCav ? "#b71c1c" : "#0d47a1") << "\">" << a.agent_id
      << "</text>\n";
  }
  s << "<text x=\"6\" y=\"" << size + 17 << "\" font-family=\"sans-serif\" font-size=\"13\">"
    << title
    << "  (grey: cars, brown: trucks, yellow: buses, purple: cyclists, green: pedestrians, red: "
       "CAVs, blue: RSUs"
    << (outlines.empty() ? "" : "; blue outlines: fused tracks") << ")"
    << "</text>\n</svg>\n";
  return s.str();
}

}  // namespace cooperrisk::tools
