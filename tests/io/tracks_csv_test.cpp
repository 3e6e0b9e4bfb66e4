// Tests of the tracks CSV reader/writer: hand-written texts for every accepted form and
// error, a bit-exact round trip of random doubles, and the real CommonRoad sample exported
// to CSV and read back.
#include "cooperrisk/io/tracks_csv.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "temp_dir.hpp"

namespace cooperrisk::io {
namespace {

const std::string kHeader(kTracksCsvHeader);
const std::string kSample = std::string(COOPERRISK_IO_TEST_DATA_DIR) + "/USA_Peach-4_8_T-1.xml";

std::string csv(const std::string& rows) { return kHeader + "\n" + rows; }

std::string read_error(const std::string& text) {
  const auto r = read_tracks_csv_string(text, "tracks.csv");
  EXPECT_FALSE(r.ok());
  return r.error;
}

TrackRow sample_row() {
  return TrackRow{"peach", 7,     0.1,   TrackType::kTruck, -8.1864, 14.4662, -2.7699,
                  6.9799,  4.572, 2.0422};
}

TEST(TracksCsvRead, ParsesRowsWithCrlfAndTrailingNewline) {
  const std::string text = kHeader + "\r\n" +
                           "peach,7,0.1,truck,-8.1864,14.4662,-2.7699,6.9799,4.572,2.0422\r\n" +
                           "peach,8,0.2,cyclist,1e3,-0,0,-1.5,0,0\r\n";
  const auto r = read_tracks_csv_string(text, "tracks.csv");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value->rows.size(), 2u);
  EXPECT_EQ(r.value->rows[0], sample_row());
  const TrackRow& b = r.value->rows[1];
  EXPECT_EQ(b.type, TrackType::kCyclist);
  EXPECT_EQ(b.x_m, 1000.0);
  EXPECT_TRUE(std::signbit(b.y_m));  // "-0" stays negative zero
  EXPECT_EQ(b.speed_mps, -1.5);      // reversing
  EXPECT_EQ(b.length_m, 0.0);        // size unknown
  EXPECT_EQ(r.value->skipped_rows, 0u);
}

TEST(TracksCsvRead, AcceptsNoFinalNewlineBlankLinesBomAndBlanks) {
  const std::string text = "\xEF\xBB\xBF" + kHeader + "\n\n" +
                           " peach , 7 ,0.1, truck,-8.1864,14.4662,-2.7699,6.9799,4.572,2.0422\n"
                           "   \n"
                           "peach,9,0.3,bus,1,2,3,4,5,6";  // no final newline
  const auto r = read_tracks_csv_string(text, "tracks.csv");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value->rows.size(), 2u);
  EXPECT_EQ(r.value->rows[0], sample_row());
  EXPECT_EQ(r.value->rows[1].track_id, 9);
  EXPECT_EQ(r.value->rows[1].width_m, 6.0);
}

TEST(TracksCsvRead, HeaderOnlyIsAnEmptyTable) {
  for (const std::string& text : {kHeader, kHeader + "\n", kHeader + "\r\n"}) {
    const auto r = read_tracks_csv_string(text, "t.csv");
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_TRUE(r.value->rows.empty());
  }
}

TEST(TracksCsvErrors, NotANumberNamesFileLineAndColumn) {
  // Line 1 is the header, so the third data row is line 4.
  const std::string good = "s,1,0,car,0,0,0,0,1,1\n";
  EXPECT_EQ(read_error(csv(good + good + "s,1,0.3,car,0,0,0,abc,1,1\n")),
            "tracks.csv:4: column speed_mps: \"abc\" is not a number");
  EXPECT_EQ(read_error(csv("s,1,0,car,1.5.2,0,0,0,1,1\n")),
            "tracks.csv:2: column x_m: \"1.5.2\" is not a number");
  EXPECT_EQ(read_error(csv("s,1,0,car,0,,0,0,1,1\n")),
            "tracks.csv:2: column y_m: is empty, expected a number");
  EXPECT_EQ(read_error(csv("s,1,0,car,0,0,0,0,1,1e999\n")),
            "tracks.csv:2: column width_m: \"1e999\" is out of range");
  EXPECT_EQ(read_error(csv("s,1,0,car,+1,0,0,0,1,1\n")),
            "tracks.csv:2: column x_m: \"+1\" is not a number");
}

TEST(TracksCsvErrors, NonFiniteValuesAreErrorsNotZero) {
  EXPECT_EQ(read_error(csv("s,1,0,car,0,0,nan,0,1,1\n")),
            "tracks.csv:2: column heading_rad: \"nan\" is not a finite number");
  EXPECT_EQ(read_error(csv("s,1,inf,car,0,0,0,0,1,1\n")),
            "tracks.csv:2: column timestamp_s: \"inf\" is not a finite number");
  EXPECT_EQ(read_error(csv("s,1,0,car,0,-infinity,0,0,1,1\n")),
            "tracks.csv:2: column y_m: \"-infinity\" is not a finite number");
  EXPECT_EQ(read_error(csv("s,1,0,car,0,0,0,0,NaN,1\n")),
            "tracks.csv:2: column length_m: \"NaN\" is not a finite number");
}

TEST(TracksCsvErrors, ColumnCountTypeIdAndSizes) {
  EXPECT_EQ(read_error(csv("s,1,0,car,0,0,0,0,1\n")), "tracks.csv:2: expected 10 columns, got 9");
  EXPECT_EQ(read_error(csv("s,1,0,car,0,0,0,0,1,1,\n")),
            "tracks.csv:2: expected 10 columns, got 11");
  EXPECT_EQ(read_error(csv("s,1,0,Car,0,0,0,0,1,1\n")),
            "tracks.csv:2: column type: \"Car\" is not a known type (expected one of: car, truck, "
            "bus, pedestrian, cyclist, motorcycle, other)");
  EXPECT_EQ(read_error(csv("s,1.5,0,car,0,0,0,0,1,1\n")),
            "tracks.csv:2: column track_id: \"1.5\" is not an integer");
  EXPECT_EQ(read_error(csv("s,99999999999999999999,0,car,0,0,0,0,1,1\n")),
            "tracks.csv:2: column track_id: \"99999999999999999999\" is out of range (64-bit)");
  EXPECT_EQ(read_error(csv("s,1,0,car,0,0,0,0,-4.5,1\n")),
            "tracks.csv:2: column length_m: \"-4.5\" is negative, expected a size >= 0");
  EXPECT_EQ(read_error(csv(" ,1,0,car,0,0,0,0,1,1\n")), "tracks.csv:2: column scene_id: is empty");
  EXPECT_EQ(read_error(csv("\"s\",1,0,car,0,0,0,0,1,1\n")),
            "tracks.csv:2: column scene_id: \"\"s\"\" contains '\"' (quoted fields are not "
            "supported)");
}

TEST(TracksCsvErrors, MissingOrDifferentHeader) {
  const std::string must = " (the header must be \"" + kHeader + "\")";
  EXPECT_EQ(read_error(""),
            "tracks.csv: empty input, expected the header line \"" + kHeader + "\"");
  EXPECT_EQ(read_error("s,1,0,car,0,0,0,0,1,1\n"),
            "tracks.csv:1: header column 1 is \"s\", expected \"scene_id\"" + must);
  EXPECT_EQ(
      read_error("scene_id,track_id,time,type,x_m,y_m,heading_rad,speed_mps,length_m,width_m"),
      "tracks.csv:1: header column 3 is \"time\", expected \"timestamp_s\"" + must);
  EXPECT_EQ(read_error(kHeader + ",height_m\n"),
            "tracks.csv:1: header has 11 columns, expected 10" + must);
  EXPECT_EQ(read_error("\nfoo"), "tracks.csv:1: the header line is empty" + must);
}

TEST(TracksCsvLenient, SkipsBadRowsCountsThemAndKeepsTheFirstMessages) {
  std::string rows;
  for (int i = 0; i < 5; ++i) rows += "s," + std::to_string(i) + ",0,car,0,0,0,0,1,1\n";
  rows += "s,5,0,car,0,0,0,nan,1,1\n";  // line 7
  rows += "s,6,0,car\n";                // line 8
  rows += "s,7,0,boat,0,0,0,0,1,1\n";   // line 9
  rows += "s,8,0,car,0,0,0,0,1,1\n";
  TracksCsvOptions options;
  options.bad_rows = BadRowPolicy::kSkip;
  options.max_problems = 2;
  const auto r = read_tracks_csv_string(csv(rows), "big.csv", options);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->rows.size(), 6u);
  EXPECT_EQ(r.value->rows.back().track_id, 8);
  EXPECT_EQ(r.value->skipped_rows, 3u);
  ASSERT_EQ(r.value->problems.size(), 2u);
  EXPECT_EQ(r.value->problems[0], "big.csv:7: column speed_mps: \"nan\" is not a finite number");
  EXPECT_EQ(r.value->problems[1], "big.csv:8: expected 10 columns, got 4");
  // The same text fails under the default (strict) policy at the first bad row.
  EXPECT_EQ(read_tracks_csv_string(csv(rows), "big.csv").error,
            "big.csv:7: column speed_mps: \"nan\" is not a finite number");
  // A bad header is fatal even when skipping rows.
  EXPECT_FALSE(read_tracks_csv_string("x\n" + rows, "big.csv", options).ok());
}

double random_finite_double(std::mt19937_64& rng) {
  while (true) {
    const double d = std::bit_cast<double>(rng());
    if (std::isfinite(d)) return d;
  }
}

TEST(TracksCsvRoundTrip, WriteThenReadIsBitIdentical) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> coord(-5000.0, 5000.0);
  std::vector<TrackRow> rows;
  const std::vector<double> specials = {0.1 + 0.2,
                                        -0.0,
                                        std::numeric_limits<double>::denorm_min(),
                                        std::numeric_limits<double>::max(),
                                        std::numeric_limits<double>::lowest(),
                                        std::numeric_limits<double>::min(),
                                        1e-300,
                                        123456789.123456789};
  for (int i = 0; i < 400; ++i) {
    TrackRow r;
    r.scene_id = "scene-" + std::to_string(i % 3);
    r.track_id = (i % 2 == 0 ? -1 : 1) * static_cast<std::int64_t>(rng() >> 2);
    r.type = static_cast<TrackType>(i % 7);
    // Every field sees uniform values, arbitrary bit patterns and the special values.
    const auto pick = [&](int k) {
      if (i < static_cast<int>(specials.size())) return specials[(i + k) % specials.size()];
      return i % 2 == 0 ? coord(rng) : random_finite_double(rng);
    };
    r.timestamp_s = pick(0);
    r.x_m = pick(1);
    r.y_m = pick(2);
    r.heading_rad = pick(3);
    r.speed_mps = pick(4);
    r.length_m = std::abs(pick(5));
    r.width_m = std::abs(pick(6));
    rows.push_back(r);
  }
  const auto text = write_tracks_csv(rows);
  ASSERT_TRUE(text.ok()) << text.error;
  const auto back = read_tracks_csv_string(*text.value, "rt.csv");
  ASSERT_TRUE(back.ok()) << back.error;
  ASSERT_EQ(back.value->rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrackRow& a = rows[i];
    const TrackRow& b = back.value->rows[i];
    EXPECT_EQ(a.scene_id, b.scene_id);
    EXPECT_EQ(a.track_id, b.track_id);
    EXPECT_EQ(a.type, b.type);
    for (const auto& [x, y] : {std::pair{a.timestamp_s, b.timestamp_s},
                               {a.x_m, b.x_m},
                               {a.y_m, b.y_m},
                               {a.heading_rad, b.heading_rad},
                               {a.speed_mps, b.speed_mps},
                               {a.length_m, b.length_m},
                               {a.width_m, b.width_m}}) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y))
          << "row " << i << ": " << x << " read back as " << y;
    }
  }
}

TEST(TracksCsvWrite, WritesTheHeaderAndShortestNumbers) {
  const auto text = write_tracks_csv({sample_row()});
  ASSERT_TRUE(text.ok()) << text.error;
  EXPECT_EQ(*text.value,
            kHeader + "\npeach,7,0.1,truck,-8.1864,14.4662,-2.7699,6.9799,4.572,2.0422\n");
}

TEST(TracksCsvWrite, RejectsRowsTheReaderWouldReject) {
  auto row = sample_row();
  row.speed_mps = std::nan("");
  EXPECT_EQ(write_tracks_csv({sample_row(), row}).error,
            "row 1 (scene \"peach\", track 7): column speed_mps: nan is not a finite number");
  row = sample_row();
  row.width_m = -1.0;
  EXPECT_EQ(write_tracks_csv({row}).error,
            "row 0 (scene \"peach\", track 7): column width_m: -1 is negative, expected a size "
            ">= 0");
  for (const std::string& bad : std::vector<std::string>{"a,b", "a\nb", " a", "a\r"}) {
    row = sample_row();
    row.scene_id = bad;
    const auto e = write_tracks_csv({row}).error;
    EXPECT_NE(e.find("column scene_id: "), std::string::npos) << e;
  }
  row.scene_id = "";
  EXPECT_EQ(write_tracks_csv({row}).error,
            "row 0 (scene \"\", track 7): column scene_id: is empty");
}

TEST(TracksCsvFile, WritesAndReadsAFileAndNamesMissingFiles) {
  test::TempDir dir;
  const std::string path = (dir.path() / "out.csv").string();
  const auto status = write_tracks_csv_file(path, {sample_row()});
  ASSERT_TRUE(status.ok()) << status.error;
  const auto r = read_tracks_csv_file(path);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->rows, std::vector<TrackRow>{sample_row()});

  const auto missing = read_tracks_csv_file("/nonexistent/dir/tracks.csv");
  EXPECT_EQ(missing.error,
            "tracks.csv: cannot open file '/nonexistent/dir/tracks.csv' (missing or not a regular "
            "file)");
  EXPECT_EQ(write_tracks_csv_file("/nonexistent/dir/x.csv", {}).error,
            "x.csv: cannot open file '/nonexistent/dir/x.csv' for writing");
  // A bad row inside a file names the file and the line.
  dir.write("bad.csv", csv("s,1,0,car,0,0,0,abc,1,1\n"));
  EXPECT_EQ(read_tracks_csv_file((dir.path() / "bad.csv").string()).error,
            "bad.csv:2: column speed_mps: \"abc\" is not a number");
}

TEST(TracksGroup, GroupsBySceneAndTrackAndSortsByTime) {
  auto row = [](std::string scene, std::int64_t id, double t) {
    TrackRow r = sample_row();
    r.scene_id = std::move(scene);
    r.track_id = id;
    r.timestamp_s = t;
    return r;
  };
  auto dup = row("a", 1, 0.5);
  dup.x_m = 99.0;  // same (scene, track, time) as an earlier row: keeps file order
  const auto tracks = group_tracks({row("b", 1, 0.2), row("a", 2, 0.3), row("a", 1, 0.5),
                                    row("b", 1, 0.1), row("a", 1, 0.0), dup});
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[0].scene_id, "a");
  EXPECT_EQ(tracks[0].track_id, 1);
  ASSERT_EQ(tracks[0].rows.size(), 3u);
  EXPECT_EQ(tracks[0].rows[0].timestamp_s, 0.0);
  EXPECT_EQ(tracks[0].rows[1].timestamp_s, 0.5);
  EXPECT_EQ(tracks[0].rows[1].x_m, sample_row().x_m);
  EXPECT_EQ(tracks[0].rows[2].x_m, 99.0);
  EXPECT_EQ(tracks[1].track_id, 2);
  EXPECT_EQ(tracks[2].scene_id, "b");
  EXPECT_EQ(tracks[2].rows[0].timestamp_s, 0.1);
  EXPECT_EQ(tracks[2].rows[1].timestamp_s, 0.2);
}

TEST(TracksTypes, NamesCommonRoadTypesAndObjectClasses) {
  for (std::size_t i = 0; i < kTrackTypeNames.size(); ++i) {
    const auto t = static_cast<TrackType>(i);
    EXPECT_EQ(track_type_from_string(to_string(t)), t);
  }
  EXPECT_EQ(track_type_from_commonroad("bicycle"), TrackType::kCyclist);
  EXPECT_EQ(track_type_from_commonroad("car"), TrackType::kCar);
  EXPECT_EQ(track_type_from_commonroad("taxi"), TrackType::kCar);
  EXPECT_EQ(track_type_from_commonroad("motorcycle"), TrackType::kMotorcycle);
  EXPECT_EQ(track_type_from_commonroad("unknown"), TrackType::kOther);
  EXPECT_EQ(track_type_from_commonroad("parkedVehicle"), TrackType::kOther);
  EXPECT_EQ(track_type_from_commonroad("cyclist"), TrackType::kOther);
  EXPECT_EQ(to_object_class(TrackType::kCyclist), msg::ObjectClass::kCyclist);
  EXPECT_EQ(to_object_class(TrackType::kOther), msg::ObjectClass::kUnknown);
}

TEST(TracksCommonRoad, SampleExportsToCsvAndReadsBackEqual) {
  const auto scenario = read_commonroad_file(kSample);
  ASSERT_TRUE(scenario.ok()) << scenario.error;
  const auto rows = tracks_from_commonroad(*scenario.value);
  std::size_t states = 0;
  for (const auto& o : scenario.value->obstacles) states += o.states.size();
  ASSERT_EQ(rows.size(), states);
  // First state of the first obstacle (507, a car; values checked in commonroad_test).
  const TrackRow& first = rows.front();
  EXPECT_EQ(first.scene_id, "USA_Peach-4_8_T-1");
  EXPECT_EQ(first.track_id, 507);
  EXPECT_EQ(first.type, TrackType::kCar);
  EXPECT_EQ(first.timestamp_s, 0.0);
  EXPECT_EQ(first.x_m, -8.1864);
  EXPECT_EQ(first.y_m, 14.4662);
  EXPECT_EQ(first.heading_rad, -2.7699);
  EXPECT_EQ(first.speed_mps, 6.9799);
  EXPECT_EQ(first.length_m, 4.572);
  EXPECT_EQ(first.width_m, 2.0422);
  EXPECT_EQ(rows[1].timestamp_s, 1 * scenario.value->time_step_s);

  test::TempDir dir;
  const std::string path = (dir.path() / "peach.csv").string();
  const auto status = write_tracks_csv_file(path, rows);
  ASSERT_TRUE(status.ok()) << status.error;
  const auto back = read_tracks_csv_file(path);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value->rows, rows);

  const auto tracks = group_tracks(back.value->rows);
  EXPECT_EQ(tracks.size(), scenario.value->obstacles.size());
  for (const auto& t : tracks) {
    for (std::size_t i = 1; i < t.rows.size(); ++i) {
      EXPECT_LT(t.rows[i - 1].timestamp_s, t.rows[i].timestamp_s) << "track " << t.track_id;
    }
  }
}

}  // namespace
}  // namespace cooperrisk::io
