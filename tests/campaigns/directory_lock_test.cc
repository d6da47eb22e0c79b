// One writer per output directory (campaigns/directory_lock.h): the lock
// held by another process, here util-linux flock(1) taking the same flock(2)
// lock independently of Ridgeline's code, or a `ridgeline run` in progress,
// refuses every writer with exit 73 and the holder's pid; a holder killed
// with SIGKILL leaves its lock file behind, which blocks nobody.
#include "campaigns/directory_lock.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

namespace fs = std::filesystem;

/// The pid written at the start of `file`, waiting up to 60 s for it to
/// appear (0 if it does not).
long WaitForPid(const fs::path& file, long expected = 0) {
  for (int attempt = 0; attempt < 6000; ++attempt) {
    std::ifstream in(file);
    long pid = 0;
    if (in >> pid && pid > 0 && (expected == 0 || pid == expected)) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

/// A child process (its own process group) running `program` with `arguments`.
class Child {
 public:
  explicit Child(std::vector<std::string> arguments) {
    std::vector<char*> argv;
    argv.reserve(arguments.size() + 1);
    for (std::string& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
  }
  ~Child() { Kill(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  pid_t pid() const { return pid_; }
  void Kill() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

/// flock(1) holding `directory`'s lock file; the shell it runs writes its pid
/// there, as Ridgeline does, and then sleeps.
class FlockHolder : public Child {
 public:
  explicit FlockHolder(const fs::path& directory)
      : Child({"flock", "--exclusive", "--nonblock", (directory / campaigns::kLockFileName).string(), "sh", "-c",
               "echo $$ > \"$0\"; exec sleep 600", (directory / campaigns::kLockFileName).string()}),
        holder_pid_(WaitForPid(directory / campaigns::kLockFileName)) {}
  long holder_pid() const { return holder_pid_; }

 private:
  long holder_pid_;
};

std::string RunSmall(const fs::path& out, const std::string& options) {
  return "run " + test::SmallCampaign() + " --out " + out.string() + " --flights 2 --threads 1 --no-progress " +
         options;
}

void ExpectInUse(const test::CommandResult& result, long pid) {
  EXPECT_EQ(result.exit_code, 73) << result.output;
  EXPECT_NE(result.output.find("in use by another ridgeline process (pid " + std::to_string(pid) + ","),
            std::string::npos)
      << result.output;
}

TEST(DirectoryLockTest, GivenALockHeldInThisProcessThenASecondIsRefusedAndReleasingRemovesTheFile) {
  const test::TempPath directory("lock_unit");
  fs::create_directories(directory.path());
  const fs::path file = directory.path() / campaigns::kLockFileName;
  {
    const campaigns::DirectoryLock lock(directory.path());
    EXPECT_EQ(WaitForPid(file), ::getpid());
    EXPECT_TRUE(campaigns::IsEmptyApartFromLock(directory.path()));
    try {
      const campaigns::DirectoryLock second(directory.path());
      FAIL() << "a second lock was granted";
    } catch (const campaigns::DirectoryInUse& error) {
      EXPECT_EQ(error.holder_pid(), ::getpid());
    }
  }
  EXPECT_FALSE(fs::exists(file));
  const campaigns::DirectoryLock again(directory.path());
  std::ofstream(directory.path() / "other") << "x";
  EXPECT_FALSE(campaigns::IsEmptyApartFromLock(directory.path()));
}

TEST(DirectoryLockTest, GivenAnotherProcessHoldingTheLockThenEveryWriterIsRefusedWithItsPidAndNothingChanges) {
  const test::TempPath scratch("lock_held");
  const fs::path campaign = scratch.path() / "campaign", other = scratch.path() / "other";
  ASSERT_EQ(test::Ridgeline(RunSmall(campaign, "")).exit_code, 0);
  ASSERT_EQ(test::Ridgeline(RunSmall(other, "")).exit_code, 0);
  const fs::path missing = campaign / "flights" / "pid" / "000001.json";
  fs::remove(missing);
  const auto before = test::TreeContents(campaign);
  FlockHolder holder(campaign);
  ASSERT_GT(holder.holder_pid(), 0);

  ExpectInUse(test::Ridgeline(RunSmall(campaign, "--resume")), holder.holder_pid());
  ExpectInUse(test::Ridgeline(RunSmall(campaign, "--force")), holder.holder_pid());
  ExpectInUse(test::Ridgeline("merge " + other.string() + " --out " + campaign.string() + " --force"),
              holder.holder_pid());
  ExpectInUse(test::Ridgeline("report " + other.string() + " --out " + campaign.string() + " --force --worst 0"),
              holder.holder_pid());
  ExpectInUse(test::Ridgeline("world " + test::SmallCampaign() + " --out " + campaign.string() + " --force"),
              holder.holder_pid());
  auto after = test::TreeContents(campaign);
  after.erase(campaigns::kLockFileName);
  EXPECT_EQ(after, before);

  holder.Kill();
  const test::CommandResult resumed = test::Ridgeline(RunSmall(campaign, "--resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_TRUE(fs::exists(missing));
}

TEST(DirectoryLockTest, GivenAHolderKilledWithSigkillThenItsStaleLockFileBlocksNoResume) {
  const test::TempPath scratch("lock_stale");
  const fs::path reference = scratch.path() / "reference", campaign = scratch.path() / "campaign";
  ASSERT_EQ(test::Ridgeline(RunSmall(reference, "")).exit_code, 0);
  fs::copy(reference, campaign, fs::copy_options::recursive);
  fs::remove(campaign / "flights" / "cascade" / "000000.json");
  {
    FlockHolder holder(campaign);
    ASSERT_GT(holder.holder_pid(), 0);
    holder.Kill();
  }
  ASSERT_TRUE(fs::exists(campaign / campaigns::kLockFileName));  // stale: its holder is dead
  const test::CommandResult resumed = test::Ridgeline(RunSmall(campaign, "--resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_FALSE(fs::exists(campaign / campaigns::kLockFileName));
  EXPECT_EQ(test::TreeDifference(reference, campaign), "");
}

TEST(DirectoryLockTest, GivenARunInProgressThenASecondResumeOfItsDirectoryIsRefusedWithItsPid) {
  const test::TempPath scratch("lock_two_runs");
  const fs::path campaign = scratch.path() / "campaign";
  // Long enough (10,000 flights per variant on one thread) to be running
  // however loaded the machine is; killed once the second run has answered.
  const std::vector<std::string> run = {test::RidgelineBinary(),
                                        "run",
                                        test::SmallCampaign(),
                                        "--out",
                                        campaign.string(),
                                        "--flights",
                                        "10000",
                                        "--threads",
                                        "1",
                                        "--no-progress"};
  Child first(run);
  ASSERT_EQ(WaitForPid(campaign / campaigns::kLockFileName, first.pid()), first.pid());
  // `timeout`: before the lock, the second run flew the remaining flights beside the first.
  const test::CommandResult second =
      test::Run("timeout 120 " + test::RidgelineBinary() + " run " + test::SmallCampaign() + " --out " +
                campaign.string() + " --flights 10000 --threads 1 --no-progress --resume");
  ExpectInUse(second, first.pid());
  first.Kill();
}

}  // namespace
}  // namespace ridgeline
