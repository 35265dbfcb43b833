// platform::OutputFile: a finished file appears under its name only after
// commit(); before, it is "<path>.part-<pid>" beside it; a failed write
// (/dev/full, or a file over RLIMIT_FSIZE with SIGXFSZ ignored) is reported
// with the path and the OS error, removes the temporary file and leaves an
// older file of that name untouched; an unwritable path fails at open().
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "platform/output_file.hpp"

using omnileap::platform::OutputFile;

namespace {

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
bool exists(const std::string& p) { return ::access(p.c_str(), F_OK) == 0; }

struct TmpDir {
  std::string path;
  TmpDir() {
    char t[] = "/tmp/output_file_test.XXXXXX";
    path = ::mkdtemp(t);
  }
  ~TmpDir() { (void)std::system(("rm -rf '" + path + "'").c_str()); }
};

}  // namespace

TEST(OutputFile, AppearsUnderItsNameOnlyWhenCommitted) {
  TmpDir d;
  const std::string p = d.path + "/r.txt";
  const std::string part = p + ".part-" + std::to_string(::getpid());
  OutputFile o;
  ASSERT_TRUE(o.open(p.c_str())) << o.message();
  std::fprintf(o.stream(), "hello %d\n", 42);
  EXPECT_FALSE(exists(p));
  EXPECT_TRUE(exists(part));
  ASSERT_TRUE(o.commit()) << o.message();
  EXPECT_EQ(slurp(p), "hello 42\n");
  EXPECT_FALSE(exists(part));
  EXPECT_STREQ(o.message(), "");
}

TEST(OutputFile, DiscardedOrDestroyedLeavesTheOlderFile) {
  TmpDir d;
  const std::string p = d.path + "/r.txt";
  { std::ofstream(p) << "old\n"; }
  {
    OutputFile o;
    ASSERT_TRUE(o.open(p.c_str()));
    std::fprintf(o.stream(), "new\n");
  }  // never committed
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_FALSE(exists(p + ".part-" + std::to_string(::getpid())));
}

TEST(OutputFile, DevFullFailsWithThePathAndTheOsError) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full";
  OutputFile o;
  ASSERT_TRUE(o.open("/dev/full"));  // a device: written in place
  for (int i = 0; i < 10000; ++i) std::fprintf(o.stream(), "line %d\n", i);
  EXPECT_FALSE(o.ok());  // 10000 lines are more than one stdio buffer: a flush has failed
  EXPECT_FALSE(o.commit());
  EXPECT_STREQ(o.message(), "cannot write /dev/full: No space left on device");
}

TEST(OutputFile, AFileOverTheSizeLimitIsRemoved) {
  TmpDir d;
  const std::string p = d.path + "/big.txt";
  { std::ofstream(p) << "old\n"; }
  rlimit saved;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  void (*old_handler)(int) = ::signal(SIGXFSZ, SIG_IGN);  // write() then fails with EFBIG
  rlimit small = saved;
  small.rlim_cur = 8192;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  OutputFile o;
  const bool opened = o.open(p.c_str());
  if (opened)
    for (int i = 0; i < 5000; ++i) std::fprintf(o.stream(), "%08d\n", i);
  const bool committed = opened && o.commit();
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::signal(SIGXFSZ, old_handler);
  ASSERT_TRUE(opened) << o.message();
  EXPECT_FALSE(committed);
  EXPECT_EQ(std::string(o.message()), "cannot write " + p + ": File too large");
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_FALSE(exists(p + ".part-" + std::to_string(::getpid())));
}

TEST(OutputFile, AnUnwritablePathFailsAtOpen) {
  TmpDir d;
  const std::string file = d.path + "/plain";
  { std::ofstream(file) << "x"; }
  OutputFile o;
  EXPECT_FALSE(o.open((file + "/r.txt").c_str()));
  EXPECT_EQ(std::string(o.message()), "cannot write " + file + "/r.txt: Not a directory");
  EXPECT_FALSE(o.open(d.path.c_str()));
  EXPECT_EQ(std::string(o.message()), "cannot write " + d.path + ": Is a directory");
  EXPECT_FALSE(o.open(""));
}
