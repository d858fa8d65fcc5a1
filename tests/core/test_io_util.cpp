// Number formatting round trips, SHA-256 test vectors, and atomic writes.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <csignal>
#include <cstring>
#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"

using namespace fieldcal;

TEST(Numbers, FormatDoubleRoundTripsBitExactly) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 100000; ++i) {
    uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    double back = 0;
    ASSERT_TRUE(parseDouble(formatDouble(v), back)) << formatDouble(v);
    ASSERT_EQ(std::memcmp(&v, &back, sizeof v), 0) << formatDouble(v);
  }
  double v;
  EXPECT_TRUE(parseDouble("+1.5", v));
  EXPECT_FALSE(parseDouble("nan", v));
  EXPECT_FALSE(parseDouble("1e999", v));
  EXPECT_FALSE(parseDouble("1.5x", v));
  EXPECT_FALSE(parseDouble("", v));
  // One sign at most (issue 16): "+-1" used to be read as -1.
  for (const char* bad : {"+-1", "-+1", "++1", "--1", "+", "-", "+-", "+-1e3"})
    EXPECT_FALSE(parseDouble(bad, v)) << bad;
  EXPECT_TRUE(parseDouble("-1", v));
  EXPECT_EQ(v, -1.0);
  long n = 0;
  EXPECT_FALSE(parseInt("+-1", n));
  EXPECT_FALSE(parseInt("++1", n));
  EXPECT_TRUE(parseInt("+7", n));
  EXPECT_EQ(n, 7);
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(AtomicWrite, ReplacesOrLeavesTheOldFileIntact) {
  std::string dir = ::testing::TempDir() + "atomic_test";
  ::mkdir(dir.c_str(), 0755);
  std::string path = dir + "/out.txt";
  writeFileAtomically(path, "first\n");
  writeFileAtomically(path, "second\n");
  EXPECT_EQ(readFileBytes(path, 100), "second\n");
  {
    AtomicFile f(path);
    f.write("partial");
    // destroyed without commit: a crash or error mid-write
  }
  EXPECT_EQ(readFileBytes(path, 100), "second\n");
  // A failed write (the target's directory is read-only) leaves the old file in place.
  if (::geteuid() != 0) {
    ::chmod(dir.c_str(), 0555);
    EXPECT_THROW(writeFileAtomically(path, "third\n"), Error);
    ::chmod(dir.c_str(), 0755);
    EXPECT_EQ(readFileBytes(path, 100), "second\n");
  }
  // Writing onto a directory is refused without touching it.
  EXPECT_THROW(writeFileAtomically(dir, "x"), Error);
  // A full disk: with RLIMIT_FSIZE below the new content's size the write fails (EFBIG),
  // as it would with ENOSPC; the old file must survive and no temporary may be left.
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 4;
  ::setrlimit(RLIMIT_FSIZE, &small);
  EXPECT_THROW(writeFileAtomically(path, "much longer than four bytes\n"), Error);
  ::setrlimit(RLIMIT_FSIZE, &old);
  EXPECT_EQ(readFileBytes(path, 100), "second\n");
  int entries = 0;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) entries += e->d_name[0] == '.' && std::strlen(e->d_name) > 2 ? 1 : 0;
    ::closedir(d);
  }
  EXPECT_EQ(entries, 0) << "a temporary file was left behind";
  EXPECT_THROW(readFileBytes(path, 2), InputError);  // over the size limit
}

// Whole-file reads refuse non-regular files before reading: a FIFO without a writer must
// not block (alarm() is the hang guard), /dev/zero must not be read up to the cap.
TEST(ReadFileBytes, RefusesFifosAndDevicesAtOnce) {
  std::string dir = ::testing::TempDir() + "read_special";
  ::mkdir(dir.c_str(), 0755);
  std::string fifo = dir + "/cal.fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  ::alarm(20);
  try {
    readFileBytes(fifo, 1 << 20);
    ADD_FAILURE() << "a FIFO was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cal.fifo: is a FIFO"), std::string::npos) << e.what();
  }
  for (const char* dev : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    try {
      readFileBytes(dev, std::size_t(1) << 28);
      ADD_FAILURE() << dev << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is a character device"), std::string::npos) << e.what();
    }
  }
  ::alarm(0);
  EXPECT_THROW(readFileBytes(dir, 100), InputError);  // a directory
  ::unlink(fifo.c_str());
}

// -o never replaces a special file or a symbolic link, and a set of files can be
// finished before any is renamed into place.
TEST(AtomicWrite, RefusesSpecialFilesAndSymlinks) {
  std::string dir = ::testing::TempDir() + "atomic_special";
  ::mkdir(dir.c_str(), 0755);
  std::string fifo = dir + "/out.fifo", target = dir + "/target.txt", link = dir + "/link.txt";
  ::unlink(fifo.c_str());
  ::unlink(link.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_THROW(AtomicFile f(fifo), Error);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  writeFileAtomically(target, "old\n");
  ASSERT_EQ(::symlink("target.txt", link.c_str()), 0);
  EXPECT_THROW(writeFileAtomically(link, "new\n"), Error);
  ASSERT_EQ(::lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(readFileBytes(target, 100), "old\n");
  EXPECT_THROW(writeFileAtomically("/dev/null", "x"), Error);  // refused before any temporary
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));

  // finish() then commit(): both files are new only after both renames.
  std::string a = dir + "/a.txt", b = dir + "/b.txt";
  writeFileAtomically(a, "a1");
  writeFileAtomically(b, "b1");
  {
    AtomicFile fa(a), fb(b);
    fa.write("a2");
    fb.write("b2");
    fa.finish();
    fb.finish();
    EXPECT_EQ(readFileBytes(a, 100), "a1");
    fa.commit();
    fb.commit();
  }
  EXPECT_EQ(readFileBytes(a, 100), "a2");
  EXPECT_EQ(readFileBytes(b, 100), "b2");
  ::unlink(fifo.c_str());
}
