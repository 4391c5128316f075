// Column (core/io/column.h): a view reads another's memory in place; the first change copies it,
// so nothing is ever written through a view.
#include "core/io/column.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

using heft::Column;

TEST(Column, AViewReadsInPlaceAndItsFirstChangeCopies) {
    const std::vector<int> source = {4, 5, 6};
    Column<int> c = Column<int>::view(source.data(), source.size());
    EXPECT_TRUE(c.viewed());
    EXPECT_EQ(std::as_const(c).data(), source.data()) << "read where it lies";
    EXPECT_EQ(c.size(), 3u);
    EXPECT_EQ(std::as_const(c)[2], 6);
    int sum = 0;
    for (int v : c) sum += v;
    EXPECT_EQ(sum, 15);
    EXPECT_TRUE(c.viewed()) << "reading never copies";
    c.mut(0) = 40;
    EXPECT_FALSE(c.viewed());
    EXPECT_EQ(source[0], 4) << "the viewed memory is untouched";
    EXPECT_EQ(c.toVector(), (std::vector<int>{40, 5, 6}));
    c.push_back(7);
    EXPECT_EQ(c.size(), 4u);
}

TEST(Column, AssignAndClearDropTheViewAndCopiesCompareByValue) {
    const std::vector<float> source = {1.f, 2.f};
    Column<float> viewed = Column<float>::view(source.data(), source.size());
    Column<float> owned(std::vector<float>{1.f, 2.f});
    EXPECT_EQ(viewed, owned);
    viewed.assign(3, 0.5f);
    EXPECT_FALSE(viewed.viewed());
    EXPECT_EQ(viewed, (Column<float>{0.5f, 0.5f, 0.5f}));
    viewed.clear();
    EXPECT_TRUE(viewed.empty());
    EXPECT_EQ(source, (std::vector<float>{1.f, 2.f}));
}
