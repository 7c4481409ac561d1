#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/io/trajectory_io.hpp"

using namespace poiplan;
using namespace poiplan::io;
namespace fs = std::filesystem;

namespace {

class TrajectoryIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poiplan_trio_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

PolyTrajectory restToRest(double T) {
  const State a{Vec3(-2, 1, 1.5), Vec3::Zero(), Vec3::Zero()};
  const State b{Vec3(3, -1, 2.0), Vec3::Zero(), Vec3::Zero()};
  return PolyTrajectory({PolySegment::minimumJerk(a, b, T)});
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_F(TrajectoryIo, CsvHasTheHeaderAndARowEvery10msIncludingTheEnd) {
  const double T = 2.345;  // not a multiple of the step: the last row is at T itself
  const auto traj = restToRest(T);
  const auto rows = lines(trajectoryCsv(traj));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0], "t,x,y,z,vx,vy,vz,ax,ay,az");
  ASSERT_EQ(rows.size(), 1u + 235u + 1u);  // header, t = 0 .. 2.34, t = 2.345
  EXPECT_EQ(rows[1], "0.000000,-2.000000,1.000000,1.500000,0.000000,0.000000,0.000000,0.000000,"
                     "0.000000,0.000000");
  EXPECT_EQ(rows.back().substr(0, 9), "2.345000,");
  EXPECT_EQ(rows.back().substr(9, 28), "3.000000,-1.000000,2.000000,");

  writeTrajectoryCsv(path("trajectory.csv"), traj);
  const auto back = readTrajectoryCsv(path("trajectory.csv"));
  ASSERT_EQ(back.size(), rows.size() - 1);
  for (std::size_t i = 0; i < back.size(); ++i) {
    const double t = i + 1 < back.size() ? 0.01 * static_cast<double>(i) : T;
    EXPECT_NEAR(back[i].t, t, 1e-9);
    const auto s = traj.sample(t);
    EXPECT_LT((back[i].p - s.p).norm(), 1e-6);
    EXPECT_LT((back[i].v - s.v).norm(), 1e-6);
    EXPECT_LT((back[i].a - s.a).norm(), 1e-6);
  }
}

TEST_F(TrajectoryIo, NegativeValuesAndRounding) {
  const auto rows = lines(trajectoryCsv(restToRest(1.0)));
  // At t = 0.5 the midpoint (0.5, 0, 1.75) moving at 1.875 * (5, -2, 0.5).
  EXPECT_EQ(rows[51], "0.500000,0.500000,0.000000,1.750000,9.375000,-3.750000,0.937500,0.000000,"
                      "0.000000,0.000000");
}

TEST_F(TrajectoryIo, ReadingRejectsOtherFiles) {
  std::ofstream(path("bad.csv")) << "time,x\n1,2\n";
  EXPECT_THROW(readTrajectoryCsv(path("bad.csv")), FileError);
  std::ofstream(path("row.csv")) << "t,x,y,z,vx,vy,vz,ax,ay,az\n1,2,3\n";
  EXPECT_THROW(readTrajectoryCsv(path("row.csv")), FileError);
  EXPECT_THROW(readTrajectoryCsv(path("none.csv")), FileError);
}

TEST_F(TrajectoryIo, AtomicWriteReplacesWholeFilesAndLeavesNoTemporaries) {
  const std::string file = path("out.txt");
  writeFileAtomically(file, "first version\n");
  writeFileAtomically(file, "second\n");
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "second\n");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.txt");
  }
  EXPECT_EQ(entries, 1u);

  try {
    writeFileAtomically(path("missing/out.txt"), "x");
    FAIL() << "no error";
  } catch (const FileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("missing/out.txt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  }
  // A folder in the way of the target: the rename fails and the temporary is removed.
  fs::create_directories(dir_ / "taken");
  EXPECT_THROW(writeFileAtomically(path("taken"), "x"), FileError);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}
