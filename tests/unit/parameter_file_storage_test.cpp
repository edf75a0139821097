// fc_node's parameter file: save, restart (a new registry and storage over the same file)
// reads the values back; a missing, short, corrupted or foreign file gives the defaults and a
// counter; erase removes it; a save leaves no temporary file behind.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "firmware/app/linux/parameter_file_storage.hpp"

namespace {

using fc::app::linux_node::ParameterFileStorage;
using fc::params::CopyStatus;
using fc::params::ParameterId;
using fc::params::ParameterRegistry;
using fc::params::ParameterValue;
using fc::params::SetResult;

struct TempDir {
  TempDir() {
    char tmpl[] = "/tmp/fc_params_XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::remove((path + "/params.bin").c_str());
    std::remove((path + "/params.bin.tmp").c_str());
    ::rmdir(path.c_str());
  }
  std::string file() const { return path + "/params.bin"; }
  std::string path;
};

TEST(ParameterFileStorage, SavedValuesAreReadBackAfterARestart) {
  TempDir dir;
  {
    ParameterFileStorage storage(dir.file());
    ParameterRegistry r;
    EXPECT_FALSE(storage.load(r));  // first start: no file
    EXPECT_EQ(storage.counters().missing, 1U);
    ASSERT_EQ(r.set(ParameterId::kLinkHold, ParameterValue::of_real(25.0F)), SetResult::kOk);
    ASSERT_EQ(r.set(ParameterId::kGateAcceptAfter, ParameterValue::of_integer(7)), SetResult::kOk);
    ASSERT_TRUE(storage.save_parameters(r));
    ASSERT_EQ(r.set(ParameterId::kLinkHold, ParameterValue::of_real(26.0F)), SetResult::kOk);
    ASSERT_TRUE(storage.save_parameters(r));  // replaces the file
  }
  EXPECT_NE(::access((dir.file() + ".tmp").c_str(), F_OK), 0);
  ParameterFileStorage storage(dir.file());
  ParameterRegistry r;
  ASSERT_TRUE(storage.load(r));
  EXPECT_EQ(r.get(ParameterId::kLinkHold).real, 26.0F);
  EXPECT_EQ(r.get(ParameterId::kGateAcceptAfter).integer, 7);
  EXPECT_TRUE(storage.erase_parameters());
  ParameterRegistry after_erase;
  ParameterFileStorage again(dir.file());
  EXPECT_FALSE(again.load(after_erase));
  EXPECT_EQ(after_erase.words(), ParameterRegistry{}.words());
}

TEST(ParameterFileStorage, ACorruptedOrShortFileGivesTheDefaultsAndACounter) {
  TempDir dir;
  ParameterFileStorage storage(dir.file());
  ParameterRegistry r;
  ASSERT_EQ(r.set(ParameterId::kLinkHold, ParameterValue::of_real(25.0F)), SetResult::kOk);
  ASSERT_TRUE(storage.save_parameters(r));
  {
    std::fstream f(dir.file(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4 * 20);
    f.put('\x5a');  // a value byte: the CRC no longer matches
  }
  ParameterRegistry loaded;
  ParameterFileStorage reader(dir.file());
  EXPECT_FALSE(reader.load(loaded));
  EXPECT_EQ(loaded.words(), ParameterRegistry{}.words());
  EXPECT_EQ(reader.counters().record_status[static_cast<std::size_t>(CopyStatus::kBadCrc)], 1U);
  EXPECT_EQ(reader.counters().loaded_defaults, 1U);
  ::truncate(dir.file().c_str(), 100);
  EXPECT_FALSE(reader.load(loaded));
  EXPECT_EQ(reader.counters().short_file, 1U);
}

TEST(ParameterFileStorage, APathTooLongIsRefused) {
  ParameterFileStorage storage(std::string(400, 'x'));
  EXPECT_FALSE(storage.path_ok());
  ParameterRegistry r;
  EXPECT_FALSE(storage.save_parameters(r));
  EXPECT_FALSE(storage.load(r));
}

}  // namespace
