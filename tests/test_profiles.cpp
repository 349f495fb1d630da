// The Profiles type round-trips through CSV and HDF5 exactly (empty CSV fields stay NaN).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "gwflow/io/profiles.hpp"

using gwflow::Profiles;

TEST(Profiles, CsvAndHdf5RoundTrip) {
  Profiles p;
  p.z = {0.001, 0.002, 0.003};
  p.add("alpha_s", {0.6, 0.5, 0.25});
  p.add("u_f", {NAN, NAN, NAN});
  p.attributes = {{"scene.name", "t"}};
  const auto dir = std::filesystem::temp_directory_path();
  const std::string csv = (dir / "gwflow_profiles_test.csv").string(), h5 = (dir / "gwflow_profiles_test.h5").string();
  p.write_csv(csv);
  const Profiles q = Profiles::read_csv(csv);
  ASSERT_EQ(q.z.size(), 3u);
  EXPECT_DOUBLE_EQ(q.get("alpha_s")[2], 0.25);
  EXPECT_TRUE(std::isnan(q.get("u_f")[1]));
  p.write_h5(h5);
  const Profiles r = Profiles::read_h5(h5);
  EXPECT_DOUBLE_EQ(r.get("alpha_s")[1], 0.5);
  EXPECT_DOUBLE_EQ(r.z[2], 0.003);
  std::remove(csv.c_str());
  std::remove(h5.c_str());
}

TEST(Profiles, RelativeDifferenceIsExactForScaledAndShiftedProfiles) {
  Profiles b;
  b.z = {0.0, 1.0, 2.0, 3.0};
  b.add("u", {1.0, 2.0, 3.0, 4.0});
  b.add("v", {NAN, NAN, NAN, NAN});  // no finite values: skipped
  Profiles a = b;
  a.columns[0].second = {1.1, 2.2, 3.3, 4.4};  // a = 1.1 b: RMS and max relative difference 0.1
  EXPECT_NEAR(gwflow::relative_difference(a, b, {"u", "v", "w"}).worst, 0.1, 1e-12);
  EXPECT_NEAR(gwflow::relative_difference(a, b, {"u"}, true).worst, 0.1, 1e-12);
  EXPECT_EQ(gwflow::relative_difference(a, b, {"u", "v"}).fields.size(), 1u);
  // a on a finer axis, linear in z: interpolation onto b's depths is exact.
  Profiles fine;
  fine.z = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  fine.add("u", {1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0});
  EXPECT_NEAR(gwflow::relative_difference(fine, b, {"u"}).worst, 0.0, 1e-15);
}
