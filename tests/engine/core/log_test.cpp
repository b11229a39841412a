#include "engine/core/log.h"

#include <string>

#include <gtest/gtest.h>

namespace sgf {
namespace {

class LogTest : public ::testing::Test {
protected:
    void SetUp() override { saved_ = GetLogLevel(); }
    void TearDown() override { SetLogLevel(saved_); }
    LogLevel saved_ = LogLevel::kInfo;
};

TEST_F(LogTest, LevelFiltersMessages) {
    SetLogLevel(LogLevel::kWarning);
    EXPECT_EQ(GetLogLevel(), LogLevel::kWarning);
    testing::internal::CaptureStderr();
    LogInfo("hidden info");
    LogWarning("shown warning");
    LogError("shown error");
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err.find("hidden info"), std::string::npos);
    EXPECT_NE(err.find("sgfusion: warning: shown warning\n"), std::string::npos);
    EXPECT_NE(err.find("sgfusion: error: shown error\n"), std::string::npos);
}

TEST_F(LogTest, QuietSilencesEverything) {
    SetLogLevel(LogLevel::kQuiet);
    testing::internal::CaptureStderr();
    LogError("nothing");
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST_F(LogTest, WarningCounterCountsAndPrintsFirstFew) {
    SetLogLevel(LogLevel::kInfo);
    WarningCounter counter(2);
    testing::internal::CaptureStderr();
    for (int i = 0; i < 5; ++i) counter.Warn("bad frame", "bad frame " + std::to_string(i));
    counter.Warn("missing pose", "missing pose 9");
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(counter.Count("bad frame"), 5);
    EXPECT_EQ(counter.Count("missing pose"), 1);
    EXPECT_EQ(counter.Count("never"), 0);
    EXPECT_EQ(counter.Total(), 6);
    EXPECT_NE(err.find("bad frame 0"), std::string::npos);
    EXPECT_NE(err.find("bad frame 1"), std::string::npos);
    EXPECT_EQ(err.find("bad frame 2"), std::string::npos);
    EXPECT_EQ(err.find("bad frame 4"), std::string::npos);
    EXPECT_NE(err.find("further 'bad frame' warnings are only counted"), std::string::npos);
    EXPECT_NE(err.find("missing pose 9"), std::string::npos);
    EXPECT_EQ(counter.Summary(), "bad frame: 5 times\nmissing pose: 1 time\n");
}

}  // namespace
}  // namespace sgf
