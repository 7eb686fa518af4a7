#include "sphereguard/io/trajectory_file.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

// The InputError message of parsing `text` as a 6-joint trajectory ("" if it parses).
std::string error_of(const std::string& text) {
  try {
    parse_trajectory_csv(text, "t.csv", 6);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryFile, DegreesWithAWaypointColumnAndAMissingRow) {
  const JointTrajectory t = parse_trajectory_csv(
      "waypoint,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n"
      "1,90,0,-45,0,0,180\n"
      "2,,,,,,\n"
      "\n"
      "3, 1.5 ,0,0,0,0,+2\r\n",
      "t.csv", 6);
  ASSERT_EQ(t.configurations.size(), 3u);
  EXPECT_TRUE(t.degrees);
  ASSERT_TRUE(t.configurations[0].has_value());
  EXPECT_DOUBLE_EQ((*t.configurations[0])[0], M_PI / 2);
  EXPECT_DOUBLE_EQ((*t.configurations[0])[2], -M_PI / 4);
  EXPECT_DOUBLE_EQ((*t.configurations[0])[5], M_PI);
  EXPECT_FALSE(t.configurations[1].has_value());
  EXPECT_DOUBLE_EQ((*t.configurations[2])[0], 1.5 * M_PI / 180);
  EXPECT_DOUBLE_EQ((*t.configurations[2])[5], 2 * M_PI / 180);
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3, 5}));
}

TEST(TrajectoryFile, RadiansInAnyColumnOrder) {
  const JointTrajectory t =
      parse_trajectory_csv("q6,time,q5,q4,q3,q2,q1\n6,0.1,5,4,3,2,1\n", "t.csv", 6);
  ASSERT_EQ(t.configurations.size(), 1u);
  EXPECT_FALSE(t.degrees);
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ((*t.configurations[0])[j], j + 1.0);
}

TEST(TrajectoryFile, ByteOrderMarkOfSpreadsheetExportsIsSkipped) {
  const JointTrajectory t =
      parse_trajectory_csv("\xEF\xBB\xBFq1,q2,q3,q4,q5,q6\r\n1,2,3,4,5,6\r\n", "t.csv", 6);
  ASSERT_EQ(t.configurations.size(), 1u);
  EXPECT_DOUBLE_EQ((*t.configurations[0])[0], 1.0);
  EXPECT_EQ(t.lines, (std::vector<int>{2}));
  // Only at the start of the file: elsewhere the bytes are a bad cell.
  EXPECT_NE(error_of("q1,q2,q3,q4,q5,q6\n\xEF\xBB\xBF"
                     "1,2,3,4,5,6\n")
                .find("t.csv:2:"),
            std::string::npos);
}

TEST(TrajectoryFile, BadInputNamesTheFileLineAndWhatWasExpected) {
  EXPECT_EQ(error_of(""), "t.csv: empty file, expected a CSV header q1..q6");
  EXPECT_EQ(error_of("a,b\n1,2\n"),
            "t.csv:1: header: expected joint columns q1..q6 (rad) or q1_deg..q6_deg, missing q1");
  EXPECT_NE(error_of("q1,q2,q3,q4,q5,q6,q7\n").find("t.csv:1: column 'q7': the robot has 6"),
            std::string::npos);
  EXPECT_EQ(error_of("q1,q1,q2,q3,q4,q5,q6\n"), "t.csv:1: joint column q1 given twice");
  EXPECT_NE(error_of("q1,q2,q3,q4,q5,q6_deg\n").find("mix q<k> (rad) and q<k>_deg"),
            std::string::npos);
  EXPECT_EQ(error_of("q1,q2,q3,q4,q5,q6\n"), "t.csv:1: no configurations after the header");
  EXPECT_EQ(error_of("q1,q2,q3,q4,q5,q6\n1,2,3,4,5\n"),
            "t.csv:2: expected 6 cells as in the header, got 5");
  EXPECT_EQ(error_of("q1,q2,q3,q4,q5,q6\n\n1,2,3,x,5,6\n"),
            "t.csv:3: q4: expected a finite number, got 'x'");
  EXPECT_EQ(error_of("q1,q2,q3,q4,q5,q6\n1,2,3,nan,5,6\n"),
            "t.csv:2: q4: expected a finite number, got 'nan'");
  EXPECT_NE(error_of("q1,q2,q3,q4,q5,q6\n1,,3,4,5,6\n").find("t.csv:2: some joint cells are empty"),
            std::string::npos);
  EXPECT_THROW(load_trajectory_csv("no_such_trajectory.csv", 6), InputError);
}

// Degrees in a radian column are refused with a hint; plausible radians (up to one turn beyond the
// limits, so that a value past a limit is still reported as outside it) and degree files pass.
TEST(TrajectoryFile, DegreesInARadianColumnAreRefusedWithAHint) {
  const std::vector<double> bounds = plausible_radians(denso_vm6083());
  ASSERT_EQ(bounds.size(), 6u);
  EXPECT_NEAR(bounds[0], 2 * M_PI + 170 * M_PI / 180, 1e-12);
  const std::string header = "q1,q2,q3,q4,q5,q6\n";
  try {
    parse_trajectory_csv(header + "1.57,-0.17,57.3,0,1.57,0\n", "t.csv", 6, bounds);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("t.csv:2: column q3 holds 57.3"), std::string::npos) << message;
    EXPECT_NE(message.find("degrees? use q3_deg"), std::string::npos) << message;
  }
  // Negative controls: past a limit but within a turn, degree columns, and no bounds given.
  EXPECT_NO_THROW(
      parse_trajectory_csv(header + "1.57,-0.17,4.0,0,1.57,-7.0\n", "t.csv", 6, bounds));
  EXPECT_NO_THROW(
      parse_trajectory_csv("q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg\n"
                           "90,-10,75,0,90,0\n",
                           "t.csv", 6, bounds));
  EXPECT_NO_THROW(parse_trajectory_csv(header + "1.57,-0.17,57.3,0,1.57,0\n", "t.csv", 6));
}

// Columns named by the robot's joints (a URDF's names), with or without _deg, in any order; the
// q<k> names still work; a name the robot does not have is an ignored column.
TEST(TrajectoryFile, JointNamesOfTheRobotHeadTheColumns) {
  const std::vector<std::string> names = {"shoulder_pan_joint", "shoulder_lift_joint",
                                          "elbow_joint",        "wrist_1_joint",
                                          "wrist_2_joint",      "wrist_3_joint"};
  const JointTrajectory rad = parse_trajectory_csv(
      "time,wrist_3_joint,elbow_joint,shoulder_pan_joint,wrist_1_joint,shoulder_lift_joint,"
      "wrist_2_joint\n0,6,3,1,4,2,5\n",
      "t.csv", 6, {}, names);
  ASSERT_EQ(rad.configurations.size(), 1u);
  EXPECT_FALSE(rad.degrees);
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ((*rad.configurations[0])[j], j + 1.0);
  const JointTrajectory deg = parse_trajectory_csv(
      "shoulder_pan_joint_deg,q2_deg,q3_deg,q4_deg,q5_deg,wrist_3_joint_deg\n180,0,0,0,0,90\n",
      "t.csv", 6, {}, names);
  EXPECT_TRUE(deg.degrees);
  EXPECT_DOUBLE_EQ((*deg.configurations[0])[0], M_PI);
  EXPECT_DOUBLE_EQ((*deg.configurations[0])[5], M_PI / 2);
  const auto error = [&](const std::string& text, const std::vector<double>& bounds = {}) {
    try {
      parse_trajectory_csv(text, "t.csv", 6, bounds, names);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("shoulder_pan_joint,q1,q2,q3,q4,q5,q6\n"),
            "t.csv:1: joint column q1 ('shoulder_pan_joint') given twice");
  EXPECT_EQ(error("elbow,q2,q3,q4,q5,q6\n1,2,3,4,5,6\n"),
            "t.csv:1: header: expected joint columns q1..q6 (rad) or q1_deg..q6_deg or the robot's "
            "joint names (+ _deg), missing q1 ('shoulder_pan_joint')");
  EXPECT_NE(error("shoulder_pan_joint,q2,q3,q4,q5,q6_deg\n").find("mix q<k> (rad) and q<k>_deg"),
            std::string::npos);
  // Messages about a cell name its column as the header does.
  EXPECT_EQ(error("q1,q2,elbow_joint,q4,q5,q6\n1,2,x,4,5,6\n"),
            "t.csv:2: elbow_joint: expected a finite number, got 'x'");
  EXPECT_NE(error("q1,q2,elbow_joint,q4,q5,q6\n0,0,57.3,0,0,0\n", plausible_radians(denso_vm6083()))
                .find("column elbow_joint holds 57.3, more than the"),
            std::string::npos);
}

// A row or header that is not comma-separated says which separator it seems to use.
TEST(TrajectoryFile, AnotherSeparatorIsNamed) {
  const std::string header = "q1,q2,q3,q4,q5,q6\n";
  EXPECT_EQ(error_of(header + "1,2,3,4,5,6\n1;2;3;4;5;6\n"),
            "t.csv:3: expected 6 comma-separated joint values, found ';'-separated fields");
  EXPECT_EQ(error_of(header + "1\t2\t3\t4\t5\t6\n"),
            "t.csv:2: expected 6 comma-separated joint values, found tab-separated fields");
  EXPECT_EQ(error_of(header + "1 2 3 4 5 6\n"),
            "t.csv:2: expected 6 comma-separated joint values, found space-separated fields");
  EXPECT_EQ(error_of("t,q1,q2,q3,q4,q5,q6\n0|1|2|3|4|5|6\n"),
            "t.csv:2: expected 7 comma-separated cells as in the header, found '|'-separated "
            "fields");
  EXPECT_EQ(error_of("q1;q2;q3;q4;q5;q6\n"),
            "t.csv:1: header: expected comma-separated joint columns q1..q6 (rad) or "
            "q1_deg..q6_deg, found ';'-separated fields");
  // Negative control: commas but a cell short keeps the count message.
  EXPECT_EQ(error_of(header + " 1, 2, 3, 4, 5\n"),
            "t.csv:2: expected 6 cells as in the header, got 5");
}

}  // namespace
}  // namespace sphereguard
