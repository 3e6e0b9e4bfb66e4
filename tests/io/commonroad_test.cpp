// Tests of the CommonRoad reader: the real NGSIM sample (a copy in deploy/data/commonroad) and
// hand-written documents for each error path.
#include "cooperrisk/io/commonroad.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace cooperrisk::io {
namespace {

const std::string kSample = std::string(COOPERRISK_IO_TEST_DATA_DIR) + "/USA_Peach-4_8_T-1.xml";

// A minimal valid document with `body` inside the root.
std::string doc(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<commonRoad benchmarkID=\"T-1\" commonRoadVersion=\"2020a\" "
         "timeStepSize=\"0.1\">\n" +
         body + "</commonRoad>\n";
}

std::string point(const std::string& x, const std::string& y) {
  return "<point><x>" + x + "</x><y>" + y + "</y></point>";
}

std::string lanelet(int id, double y0, const std::string& extra = "", const std::string& ry = "0") {
  const std::string y = std::to_string(y0);
  return "<lanelet id=\"" + std::to_string(id) + "\"><leftBound>" +
         point("0", std::to_string(y0 + 3.0)) + point("10", std::to_string(y0 + 3.0)) +
         "</leftBound><rightBound>" + point("0", y) + point("5", y) +
         point("10", ry == "0" ? y : ry) + "</rightBound>" + extra + "</lanelet>\n";
}

std::string state(const std::string& t, const std::string& x = "1.0") {
  return "<position>" + point(x, "2.0") +
         "</position><orientation><exact>0.5</exact></orientation>"
         "<time><exact>" +
         t + "</exact></time><velocity><exact>3.0</exact></velocity>";
}

std::string obstacle(const std::string& shape, const std::string& type = "car") {
  return "<dynamicObstacle id=\"101\"><type>" + type + "</type><shape>" + shape +
         "</shape><initialState>" + state("0") + "</initialState><trajectory><state>" +
         state("2", "5") + "</state><state>" + state("1", "3") +
         "</state></trajectory></dynamicObstacle>\n";
}

const std::string kRect = "<rectangle><length>4.5</length><width>1.8</width></rectangle>";

std::string read_error(const std::string& xml) {
  const auto r = read_commonroad_string(xml, "test.xml");
  EXPECT_FALSE(r.ok());
  return r.error;
}

TEST(CommonRoadSample, ReadsHeaderLaneletsAndObstacles) {
  const auto r = read_commonroad_file(kSample);
  ASSERT_TRUE(r.ok()) << r.error;
  const auto& s = *r.value;
  EXPECT_EQ(s.benchmark_id, "USA_Peach-4_8_T-1");
  EXPECT_DOUBLE_EQ(s.time_step_s, 0.1);
  // 79 top-level <lanelet id=...> definitions (grep -c '<lanelet id'); the other 4
  // "<lanelet " occurrences are <lanelet ref=...> inside the planning problem's goal.
  EXPECT_EQ(s.lanelets.size(), 79u);
  EXPECT_EQ(s.obstacles.size(), 9u);

  const auto& l = s.lanelets.front();
  EXPECT_EQ(l.id, 43349);
  ASSERT_EQ(l.left_bound.size(), 5u);
  EXPECT_DOUBLE_EQ(l.left_bound[0].x_m, 5.293104);
  EXPECT_DOUBLE_EQ(l.left_bound[0].y_m, 81.34366);
  EXPECT_DOUBLE_EQ(l.right_bound[4].x_m, -0.6443);
  EXPECT_EQ(l.successors, std::vector<CommonRoadId>{43590});
  ASSERT_TRUE(l.adjacent_left.has_value());
  EXPECT_EQ(l.adjacent_left->id, 43341);
  EXPECT_FALSE(l.adjacent_left->same_direction);
  EXPECT_EQ(l.lanelet_type, std::optional<std::string>("urban"));

  const auto& o = s.obstacles.front();
  EXPECT_EQ(o.id, 507);
  EXPECT_EQ(o.type, "car");
  EXPECT_DOUBLE_EQ(o.length_m, 4.572);
  EXPECT_DOUBLE_EQ(o.width_m, 2.0422);
  ASSERT_EQ(o.states.size(), 3u);
  EXPECT_EQ(o.states[0].time_step, 0);
  EXPECT_DOUBLE_EQ(o.states[0].x_m, -8.1864);
  EXPECT_DOUBLE_EQ(o.states[0].y_m, 14.4662);
  EXPECT_DOUBLE_EQ(o.states[0].orientation_rad, -2.7699);
  EXPECT_DOUBLE_EQ(o.states[0].velocity_mps, 6.9799);
  EXPECT_DOUBLE_EQ(o.states[1].x_m, -8.6807);

  for (const auto& ob : s.obstacles) {
    EXPECT_FALSE(ob.states.empty());
    EXPECT_TRUE(
        std::is_sorted(ob.states.begin(), ob.states.end(),
                       [](const auto& a, const auto& b) { return a.time_step < b.time_step; }))
        << "obstacle " << ob.id;
  }
}

TEST(CommonRoadSample, ConvertsToLaneGraphAndVehiclesSitOnLanes) {
  const auto r = read_commonroad_file(kSample);
  ASSERT_TRUE(r.ok()) << r.error;
  const auto g = to_lane_graph(*r.value);
  ASSERT_TRUE(g.ok()) << g.error;
  EXPECT_EQ(g.graph->lanes().size(), r.value->lanelets.size());
  for (const auto& lanelet : r.value->lanelets) {
    const auto* lane = g.graph->lane(lanelet.id);
    ASSERT_NE(lane, nullptr);
    EXPECT_EQ(lane->successors, lanelet.successors);
    for (auto succ : lane->successors) EXPECT_NE(g.graph->lane(succ), nullptr);
  }
  const auto* first = g.graph->lane(43349);
  ASSERT_NE(first, nullptr);
  // Mean of the 5 paired bound distances in the file (2.738, 2.783, 2.851, 3.102, 3.108 m).
  EXPECT_NEAR(first->width_m, 2.916, 0.002);
  EXPECT_EQ(first->turn, map::TurnType::kStraight);

  // A vehicle's initial position lies within half its nearest lane's width + 1.0 m of
  // that lane's centre line for at least 8 of the 9 obstacles (measured: all 9).
  constexpr double kMarginM = 1.0;
  int on_lane = 0;
  std::string off_lane;
  for (const auto& ob : r.value->obstacles) {
    const auto& st = ob.states.front();
    const auto m = g.graph->nearest_lane({st.x_m, st.y_m}, 50.0);
    ASSERT_TRUE(m.has_value()) << "obstacle " << ob.id;
    const double half = 0.5 * g.graph->lane(m->lane_id)->width_m;
    if (m->projection.distance_m <= half + kMarginM)
      ++on_lane;
    else
      off_lane += " obstacle " + std::to_string(ob.id) + " is " +
                  std::to_string(m->projection.distance_m) + " m from lane " +
                  std::to_string(m->lane_id);
  }
  EXPECT_GE(on_lane, 8) << off_lane;
}

TEST(CommonRoadString, SortsStatesAndKeepsUnknownTypes) {
  const auto r =
      read_commonroad_string(doc(lanelet(1, 0.0) + obstacle(kRect, "hovercraft")), "t.xml");
  ASSERT_TRUE(r.ok()) << r.error;
  const auto& o = r.value->obstacles.at(0);
  EXPECT_EQ(o.type, "hovercraft");
  ASSERT_EQ(o.states.size(), 3u);
  EXPECT_EQ(o.states[1].time_step, 1);
  EXPECT_DOUBLE_EQ(o.states[1].x_m, 3.0);
  EXPECT_EQ(o.states[2].time_step, 2);
}

TEST(CommonRoadString, IntervalValuesAreReadAsMidpoint) {
  const std::string s =
      "<position>" + point("1", "2") +
      "</position><orientation><intervalStart>0.2</intervalStart><intervalEnd>0.4</intervalEnd>"
      "</orientation><time><intervalStart>3</intervalStart><intervalEnd>3</intervalEnd></time>"
      "<velocity><exact>1</exact></velocity>";
  const auto r = read_commonroad_string(
      doc("<dynamicObstacle id=\"5\"><type>bus</type><shape>" + kRect + "</shape><initialState>" +
          s + "</initialState></dynamicObstacle>"),
      "t.xml");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_NEAR(r.value->obstacles[0].states[0].orientation_rad, 0.3, 1e-12);
  EXPECT_EQ(r.value->obstacles[0].states[0].time_step, 3);
}

TEST(CommonRoadLaneGraph, ResamplesUnequalBoundsAndClassifiesTurns) {
  // Lanelet 1: left bound 2 points, right bound 3 points -> 3 centre points.
  // Lanelet 2: turns left by 90 degrees.
  const std::string left_turn = "<lanelet id=\"2\"><leftBound>" + point("10", "3") +
                                point("12", "3") + point("12", "13") + "</leftBound><rightBound>" +
                                point("10", "0") + point("15", "0") + point("15", "13") +
                                "</rightBound></lanelet>";
  const auto r =
      read_commonroad_string(doc(lanelet(1, 0.0, "<successor ref=\"2\"/>") + left_turn), "t.xml");
  ASSERT_TRUE(r.ok()) << r.error;
  const auto g = to_lane_graph(*r.value);
  ASSERT_TRUE(g.ok()) << g.error;
  const auto* l1 = g.graph->lane(1);
  ASSERT_EQ(l1->centre.points().size(), 3u);
  EXPECT_DOUBLE_EQ(l1->centre.points()[1].x_m, 5.0);
  EXPECT_DOUBLE_EQ(l1->centre.points()[1].y_m, 1.5);
  EXPECT_DOUBLE_EQ(l1->width_m, 3.0);
  EXPECT_EQ(l1->turn, map::TurnType::kStraight);
  EXPECT_EQ(g.graph->lane(2)->turn, map::TurnType::kLeft);
  EXPECT_EQ(g.graph->lane(2)->predecessors, std::vector<map::LaneId>{1});
}

TEST(CommonRoadLaneGraph, UnknownSuccessorIsReportedByLaneGraph) {
  const auto r = read_commonroad_string(doc(lanelet(1, 0.0, "<successor ref=\"99\"/>")), "t.xml");
  ASSERT_TRUE(r.ok()) << r.error;
  const auto g = to_lane_graph(*r.value);
  EXPECT_FALSE(g.ok());
  EXPECT_NE(g.error.find("99"), std::string::npos) << g.error;
}

TEST(CommonRoadErrors, NotANumberInBound) {
  const auto e = read_error(doc(lanelet(43349, 0.0, "", "abc")));
  EXPECT_EQ(e, "test.xml: lanelet 43349: rightBound point 3: <y> is not a number ('abc')");
}

TEST(CommonRoadErrors, NanAndInfinityAreRejected) {
  EXPECT_NE(read_error(doc(lanelet(7, 0.0, "", "nan")))
                .find("lanelet 7: rightBound point 3: <y> is not a number ('nan')"),
            std::string::npos);
  EXPECT_NE(read_error(doc(lanelet(7, 0.0, "", "inf"))).find("is not a number ('inf')"),
            std::string::npos);
  const std::string nan_len = "<rectangle><length>NaN</length><width>1.8</width></rectangle>";
  EXPECT_EQ(read_error(doc(obstacle(nan_len))),
            "test.xml: dynamicObstacle 101: <shape>/<rectangle>/<length> is not a number ('NaN')");
}

TEST(CommonRoadErrors, MissingElementsAndAttributes) {
  EXPECT_EQ(read_error(doc(obstacle("<rectangle><width>1.8</width></rectangle>"))),
            "test.xml: dynamicObstacle 101: missing <shape>/<rectangle>/<length>");
  EXPECT_EQ(read_error(doc(obstacle("<circle><radius>1</radius></circle>"))),
            "test.xml: dynamicObstacle 101: missing <shape>/<rectangle>");
  EXPECT_EQ(read_error(doc("<lanelet><leftBound/></lanelet>")),
            "test.xml: lanelet at line 3: missing attribute id");
  EXPECT_EQ(read_error(doc(lanelet(3, 0.0, "<successor/>"))),
            "test.xml: lanelet 3: <successor> missing attribute ref");
  EXPECT_EQ(read_error(doc(lanelet(3, 0.0, "<adjacentLeft ref=\"4\" drivingDir=\"up\"/>"))),
            "test.xml: lanelet 3: <adjacentLeft> attribute drivingDir is 'up', expected 'same' or "
            "'opposite'");
  EXPECT_EQ(read_error("<commonRoad benchmarkID=\"x\"/>"),
            "test.xml: <commonRoad>: missing attribute timeStepSize");
  EXPECT_EQ(read_error("<commonRoad benchmarkID=\"x\" timeStepSize=\"-1\"/>"),
            "test.xml: <commonRoad>: attribute timeStepSize is not a positive number ('-1')");
  EXPECT_EQ(read_error(doc("<lanelet id=\"x1\"/>")),
            "test.xml: lanelet at line 3: attribute id is not an integer ('x1')");
  EXPECT_EQ(
      read_error(doc("<lanelet id=\"4\"><leftBound>" + point("0", "0") + "</leftBound></lanelet>")),
      "test.xml: lanelet 4: <leftBound> has 1 point(s), expected at least 2");
  EXPECT_EQ(read_error(doc("<dynamicObstacle id=\"9\"><type>car</type><shape>" + kRect +
                           "</shape></dynamicObstacle>")),
            "test.xml: dynamicObstacle 9: missing <initialState>");
  const std::string no_velocity =
      "<dynamicObstacle id=\"9\"><type>car</type><shape>" + kRect +
      "</shape><initialState><position>" + point("1", "2") +
      "</position><orientation><exact>0</exact></orientation><time><exact>0</exact></time>"
      "</initialState></dynamicObstacle>";
  EXPECT_EQ(read_error(doc(no_velocity)),
            "test.xml: dynamicObstacle 9: initialState: missing <velocity>");
}

TEST(CommonRoadErrors, WrongRoot) {
  EXPECT_EQ(read_error("<?xml version=\"1.0\"?><foo/>"),
            "test.xml: not a CommonRoad file (root element is <foo>)");
  EXPECT_EQ(read_error(""), "test.xml: XML syntax error at line 0: XML_ERROR_EMPTY_DOCUMENT");
}

TEST(CommonRoadErrors, MalformedXmlNamesTheLine) {
  const std::string bad =
      "<?xml version=\"1.0\"?>\n<commonRoad benchmarkID=\"x\" timeStepSize=\"0.1\">\n"
      "  <lanelet id=\"1\">\n    <leftBound>\n  </lanelet>\n</commonRoad>\n";
  const auto e = read_error(bad);
  EXPECT_EQ(e.rfind("test.xml: XML syntax error at line ", 0), 0u) << e;
  // tinyxml2 names the line where the unclosed <leftBound> starts.
  EXPECT_EQ(e, "test.xml: XML syntax error at line 4: XML_ERROR_MISMATCHED_ELEMENT");
}

TEST(CommonRoadErrors, MissingFile) {
  const auto r = read_commonroad_file("/nonexistent/dir/USA_Missing.xml");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(
      r.error.rfind("USA_Missing.xml: cannot open file '/nonexistent/dir/USA_Missing.xml'", 0), 0u)
      << r.error;
}

}  // namespace
}  // namespace cooperrisk::io
