#include "engine/io/label_set.h"

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace sgf::io {
namespace {

TEST(LabelSetTest, NamesRoundTripToIds) {
    for (int i = 0; i < kNumClasses; ++i) EXPECT_EQ(ClassIdFromName(kClassNames[i]), i);
    for (int i = 0; i < kNumPredicates; ++i) EXPECT_EQ(PredicateIdFromName(kPredicateNames[i]), i);
    EXPECT_EQ(ClassIdFromName("refridgerator"), ClassIdFromName("refrigerator"));
    EXPECT_EQ(ClassIdFromName("lamp"), std::nullopt);
    EXPECT_EQ(PredicateIdFromName("same part"), kSamePart);
    EXPECT_EQ(PredicateIdFromName("standing on"), kStandingOn);
}

// The shipped assets list the same labels and colours as the code.
TEST(LabelSetTest, AssetsMatchTheCode) {
    std::ifstream classes(std::string(SGF_SOURCE_DIR) + "/assets/labels/classes.txt");
    ASSERT_TRUE(classes.good());
    std::string line;
    int rows = 0;
    while (std::getline(classes, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream in(line);
        int id = -1, r = 0, g = 0, b = 0;
        in >> id;
        std::string rest, word, name;
        std::vector<std::string> words;
        while (in >> word) words.push_back(word);
        ASSERT_GE(words.size(), 4u) << line;
        b = std::stoi(words.back()), words.pop_back();
        g = std::stoi(words.back()), words.pop_back();
        r = std::stoi(words.back()), words.pop_back();
        for (const auto& w : words) name += (name.empty() ? "" : " ") + w;
        ASSERT_EQ(id, rows);
        EXPECT_EQ(name, kClassNames[id]);
        EXPECT_EQ(ClassColor(id), (Rgb8{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                        static_cast<std::uint8_t>(b)}));
        ++rows;
    }
    EXPECT_EQ(rows, kNumClasses);
    std::ifstream predicates(std::string(SGF_SOURCE_DIR) + "/assets/labels/predicates.txt");
    rows = 0;
    while (std::getline(predicates, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto space = line.find(' ');
        EXPECT_EQ(std::stoi(line.substr(0, space)), rows);
        EXPECT_EQ(line.substr(space + 1), kPredicateNames[rows]);
        ++rows;
    }
    EXPECT_EQ(rows, kNumPredicates);
}

}  // namespace
}  // namespace sgf::io
