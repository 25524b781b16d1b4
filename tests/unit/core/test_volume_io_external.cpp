// resolveDataFile: which detached data files a header may name without permission.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TestData.h"
#include "viren/core/VolumeIO.h"

using namespace viren;
namespace fs = std::filesystem;

TEST(ResolveDataFile, InsideTheFolderOnlyUnlessAllowed) {
  const auto dir = test::scratchDir("resolve_data");
  fs::create_directories(dir / "study" / "sub");
  std::ofstream(dir / "secret.raw") << "s";
  const std::string header = (dir / "study" / "h.nhdr").string();
  EXPECT_EQ(fs::path(resolveDataFile(header, "d.raw", {})).filename(), "d.raw");
  EXPECT_EQ(fs::path(resolveDataFile(header, "sub/d.raw", {})).parent_path().filename(), "sub");
  EXPECT_EQ(fs::path(resolveDataFile(header, "my data.raw", {})).filename(), "my data.raw");
  EXPECT_THROW(resolveDataFile(header, "../secret.raw", {}), ExternalDataRefused);
  EXPECT_THROW(resolveDataFile(header, "sub/../../secret.raw", {}), ExternalDataRefused);
  EXPECT_THROW(resolveDataFile(header, (dir / "secret.raw").string(), {}), ExternalDataRefused);
  EXPECT_THROW(resolveDataFile(header, ".", {}), ExternalDataRefused);
  fs::create_symlink(dir / "secret.raw", dir / "study" / "link.raw");
  EXPECT_THROW(resolveDataFile(header, "link.raw", {}), ExternalDataRefused);
  ReadOptions allow;
  allow.allowExternalData = true;
  EXPECT_NO_THROW(resolveDataFile(header, "../secret.raw", allow));
  // A header in the root folder may name a file beside it (a string prefix "//" failed).
  EXPECT_EQ(resolveDataFile("/h.nhdr", "d.raw", {}), "/d.raw");
  // A header named by a relative path.
  const auto cwd = fs::current_path();
  fs::current_path(dir / "study");
  EXPECT_EQ(fs::path(resolveDataFile("h.nhdr", "d.raw", {})).filename(), "d.raw");
  EXPECT_THROW(resolveDataFile("h.nhdr", "../secret.raw", {}), ExternalDataRefused);
  fs::current_path(cwd);
}
