// The progress line of a run with no known end (StatusLine) from the solvers' heartbeat: a real
// steady solve's Newton iterations reach it, each line says the latest beat of each stage that
// beat since the line before, and nothing is printed before its first wait or with no listener.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "gwflow/io/heartbeat.hpp"
#include "gwflow/io/progress.hpp"
#include "steady_support.hpp"

namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

}  // namespace

TEST(StatusLine, SaysTheLatestBeatOfEachStageThatBeatSinceItsLastLine) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    gwflow::StatusLine line("solve", out, false, {0.0, 0.0});  // a line at every beat
    gwflow::heartbeat({"Newton", 3, "|r|", 2.5e-4});
    gwflow::heartbeat({"continuation", 14, "λ", 1.25});
    gwflow::heartbeat({"Newton", 4, "|r|", 1e-6});
  }
  gwflow::heartbeat({"Newton", 5, "|r|", 1.0});  // after the line: no listener, nothing printed
  const std::string s = contents(out);
  std::fclose(out);
  EXPECT_EQ(s.find("solve: Newton 3 (|r| 0.00025), 0 s elapsed\n"), 0u) << s;
  // The second line has the continuation alone (Newton did not beat since the first line), the
  // third Newton alone; none has Newton 5.
  EXPECT_NE(s.find("\nsolve: continuation 14 (λ 1.25), 0 s elapsed\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\nsolve: Newton 4 (|r| 1e-06), 0 s elapsed\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("Newton 5"), std::string::npos) << s;
}

TEST(StatusLine, ARealSolvesNewtonIterationsReachItAfterItsFirstWaitOnly) {
  std::FILE* quiet = std::tmpfile();
  std::FILE* beating = std::tmpfile();
  {
    gwflow::StatusLine line("rigid", quiet, false, {3600.0, 30.0});  // an hour before its first line
    ASSERT_TRUE(gwflow::testing_support::solve("rigid_bed.toml", {"numerics.cells=40"}).report.converged);
  }
  {
    gwflow::StatusLine line("rigid", beating, false, {0.0, 0.0});
    ASSERT_TRUE(gwflow::testing_support::solve("rigid_bed.toml", {"numerics.cells=40"}).report.converged);
  }
  EXPECT_EQ(contents(quiet), "");
  const std::string s = contents(beating);
  EXPECT_NE(s.find("rigid: Newton 0 (|r| "), std::string::npos) << s;
  EXPECT_NE(s.find("continuation "), std::string::npos) << s;
  std::fclose(quiet);
  std::fclose(beating);
}
