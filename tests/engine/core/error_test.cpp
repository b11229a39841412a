#include "engine/core/error.h"

#include <string>

#include <gtest/gtest.h>

namespace sgf {
namespace {

TEST(InputErrorTest, MessageWithFrame) {
    const InputError e("seq/frame-000012.pose.txt", 12, "pose has non-finite values");
    EXPECT_STREQ(e.what(), "seq/frame-000012.pose.txt: frame 12: pose has non-finite values");
    EXPECT_EQ(e.file(), "seq/frame-000012.pose.txt");
    ASSERT_TRUE(e.frame().has_value());
    EXPECT_EQ(*e.frame(), 12);
    EXPECT_EQ(e.reason(), "pose has non-finite values");
}

TEST(InputErrorTest, MessageWithoutFrame) {
    const InputError e("/data/x", std::nullopt, "does not exist");
    EXPECT_STREQ(e.what(), "/data/x: does not exist");
    EXPECT_FALSE(e.frame().has_value());
}

TEST(InputErrorTest, OneLineAlways) {
    const InputError e("f.txt", 0, "line one\nline two\r");
    EXPECT_STREQ(e.what(), "f.txt: frame 0: line one line two ");
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
}

TEST(InputErrorTest, IsARuntimeError) {
    try {
        throw InputError("a", 1, "b");
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "a: frame 1: b");
        return;
    }
    FAIL() << "not caught as runtime_error";
}

TEST(OutputErrorTest, NamesFile) {
    const OutputError e("/out/graph.json", "permission denied");
    EXPECT_STREQ(e.what(), "/out/graph.json: cannot write: permission denied");
}

TEST(AssertTest, DiesWithMessage) {
    EXPECT_DEATH(SGF_ASSERT_MSG(1 + 1 == 3, "arithmetic"),
                 "assertion '1 \\+ 1 == 3' failed.*arithmetic");
}

}  // namespace
}  // namespace sgf
