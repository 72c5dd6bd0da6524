#include "react/formation/interlaced.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

#include "react/formation/formation_error.hpp"

namespace react::formation {
namespace {

// The paper's robots (0.22 m x 0.19 m), 0.5 m between columns, 0.3 m between interlaced rows
// (so 0.6 m between the robots of one column).
InterlacedOptions paper_options() {
  InterlacedOptions options;
  options.lateral_spacing = 0.5;
  options.longitudinal_spacing = 0.3;
  options.robot_width = 0.19;
  options.safety_margin = 0.1;
  return options;
}

struct ExpectedSlot {
  double x;
  double y;
  int column;
  int row;
};

void expect_layout(const InterlacedLayout& layout, const std::vector<ExpectedSlot>& expected) {
  ASSERT_EQ(layout.slots.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const InterlacedSlot& slot = layout.slots[i];
    EXPECT_NEAR(slot.offset.x(), expected[i].x, 1e-12) << "slot " << i;
    EXPECT_NEAR(slot.offset.y(), expected[i].y, 1e-12) << "slot " << i;
    EXPECT_EQ(slot.column, expected[i].column) << "slot " << i;
    EXPECT_EQ(slot.row, expected[i].row) << "slot " << i;
  }
}

TEST(Interlaced, SevenRobotsInThreeColumns) {
  // 2 | 3 | 2: the centre column leads (rows 0, 2, 4), the outer ones follow (rows 1, 3).
  //
  //   x = +0.6            o
  //   x = +0.3      o           o
  //   x =  0.0            o
  //   x = -0.3      o           o
  //   x = -0.6            o
  //              y=+0.5  y=0  y=-0.5
  const Result<InterlacedLayout> layout = InterlacedGenerator(paper_options()).layout(7, 3);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->columns, 3);
  EXPECT_EQ(layout->column_counts, (std::vector<int>{2, 3, 2}));
  EXPECT_NEAR(layout->length, 1.2, 1e-12);
  EXPECT_NEAR(layout->span, 1.0, 1e-12);
  expect_layout(*layout, {{0.6, 0.0, 1, 0},
                          {0.3, 0.5, 0, 1},
                          {0.3, -0.5, 2, 1},
                          {0.0, 0.0, 1, 2},
                          {-0.3, 0.5, 0, 3},
                          {-0.3, -0.5, 2, 3},
                          {-0.6, 0.0, 1, 4}});
  // The same from the width: 1.39 m = 2 * 0.5 + 0.19 + 2 * 0.1 holds exactly three columns.
  const Result<InterlacedLayout> generated = InterlacedGenerator(paper_options()).generate(7, 1.39);
  ASSERT_TRUE(generated.ok());
  EXPECT_EQ(*generated, *layout);
}

TEST(Interlaced, EightRobotsInFourColumns) {
  // 2 | 2 | 2 | 2; the left-of-centre column (1) and its parity (3) lead.
  const Result<InterlacedLayout> layout = InterlacedGenerator(paper_options()).layout(8, 4);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->column_counts, (std::vector<int>{2, 2, 2, 2}));
  EXPECT_NEAR(layout->length, 0.9, 1e-12);
  EXPECT_NEAR(layout->span, 1.5, 1e-12);
  expect_layout(*layout, {{0.45, 0.25, 1, 0},
                          {0.45, -0.75, 3, 0},
                          {0.15, 0.75, 0, 1},
                          {0.15, -0.25, 2, 1},
                          {-0.15, 0.25, 1, 2},
                          {-0.15, -0.75, 3, 2},
                          {-0.45, 0.75, 0, 3},
                          {-0.45, -0.25, 2, 3}});
}

TEST(Interlaced, EightRobotsInTwoColumns) {
  // 4 | 4, the left column leads: a zigzag of 8 rows.
  const Result<InterlacedLayout> layout = InterlacedGenerator(paper_options()).layout(8, 2);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->column_counts, (std::vector<int>{4, 4}));
  EXPECT_NEAR(layout->length, 2.1, 1e-12);
  std::vector<ExpectedSlot> expected;
  for (int row = 0; row < 8; ++row) {
    expected.push_back({1.05 - 0.3 * row, row % 2 == 0 ? 0.25 : -0.25, row % 2, row});
  }
  expect_layout(*layout, expected);
}

TEST(Interlaced, SevenRobotsInTwoColumnsPutTheUnpairedRobotLeft) {
  const Result<InterlacedLayout> layout = InterlacedGenerator(paper_options()).layout(7, 2);
  ASSERT_TRUE(layout.ok());
  EXPECT_EQ(layout->column_counts, (std::vector<int>{4, 3}));
  EXPECT_NEAR(layout->length, 1.8, 1e-12);
  EXPECT_EQ(layout->slots.front().column, 0);
  EXPECT_EQ(layout->slots.back().column, 0);
}

TEST(Interlaced, ExtraRobotsGoToTheCentralColumnsFirst) {
  const InterlacedGenerator generator(paper_options());
  const auto counts = [&](int n, int c) { return generator.layout(n, c).value().column_counts; };
  EXPECT_EQ(counts(6, 5), (std::vector<int>{1, 1, 2, 1, 1}));
  EXPECT_EQ(counts(7, 5), (std::vector<int>{1, 2, 1, 2, 1}));
  EXPECT_EQ(counts(8, 5), (std::vector<int>{1, 2, 2, 2, 1}));
  EXPECT_EQ(counts(9, 5), (std::vector<int>{2, 2, 1, 2, 2}));
  EXPECT_EQ(counts(8, 3), (std::vector<int>{3, 2, 3}));
  EXPECT_EQ(counts(5, 4), (std::vector<int>{1, 2, 1, 1}));
  EXPECT_EQ(counts(6, 4), (std::vector<int>{1, 2, 2, 1}));
  EXPECT_EQ(counts(7, 4), (std::vector<int>{2, 2, 2, 1}));
  EXPECT_EQ(counts(3, 3), (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(counts(1, 1), (std::vector<int>{1}));
}

// The properties the convention promises, for every N and column count.
TEST(Interlaced, PropertiesForAllSmallFormations) {
  for (const double lateral : {0.5, 0.25}) {
    InterlacedOptions options = paper_options();
    options.lateral_spacing = lateral;
    const double h = options.longitudinal_spacing;
    const InterlacedGenerator generator(options);
    for (int n = 1; n <= 30; ++n) {
      for (int c = 1; c <= std::min(n, 9); ++c) {
        SCOPED_TRACE("N=" + std::to_string(n) + " C=" + std::to_string(c));
        const Result<InterlacedLayout> result = generator.layout(n, c);
        ASSERT_TRUE(result.ok());
        const InterlacedLayout& layout = *result;
        ASSERT_EQ(layout.slots.size(), static_cast<std::size_t>(n));
        EXPECT_EQ(generator.length(n, c).value(), layout.length);

        // Counts: sum N, differ by at most one.
        const auto [least, most] =
            std::minmax_element(layout.column_counts.begin(), layout.column_counts.end());
        EXPECT_LE(*most - *least, 1);
        int total = 0;
        for (const int count : layout.column_counts) total += count;
        EXPECT_EQ(total, n);

        // Symmetric y offsets (mirror-symmetric counts) unless C even and N mod C odd.
        const bool symmetric = !(c % 2 == 0 && (n % c) % 2 == 1);
        std::multiset<long> ys, mirrored;
        for (const InterlacedSlot& slot : layout.slots) {
          ys.insert(std::lround(slot.offset.y() * 1e9));
          mirrored.insert(std::lround(-slot.offset.y() * 1e9));
        }
        EXPECT_EQ(ys == mirrored, symmetric);

        // Order: front to back, then left to right; offsets follow rows and columns.
        for (std::size_t i = 0; i < layout.slots.size(); ++i) {
          const InterlacedSlot& slot = layout.slots[i];
          EXPECT_NEAR(slot.offset.x(), 0.5 * layout.length - slot.row * h, 1e-12);
          EXPECT_NEAR(slot.offset.y(), (0.5 * (c - 1) - slot.column) * lateral, 1e-12);
          if (i > 0) {
            const InterlacedSlot& previous = layout.slots[i - 1];
            EXPECT_TRUE(previous.row < slot.row ||
                        (previous.row == slot.row && previous.column < slot.column));
          }
        }

        // Bounding box centred on the origin.
        const Eigen::Matrix2Xd offsets = layout.offsets();
        const Eigen::Vector2d low = offsets.rowwise().minCoeff();
        const Eigen::Vector2d high = offsets.rowwise().maxCoeff();
        EXPECT_NEAR(low.x() + high.x(), 0.0, 1e-12);
        EXPECT_NEAR(low.y() + high.y(), 0.0, 1e-12);
        EXPECT_NEAR(high.x() - low.x(), layout.length, 1e-12);
        EXPECT_NEAR(high.y() - low.y(), layout.span, 1e-12);

        // Per column: uniform spacing 2h; adjacent columns staggered by one row (h).
        std::vector<std::vector<int>> rows(static_cast<std::size_t>(c));
        for (const InterlacedSlot& slot : layout.slots) {
          rows[static_cast<std::size_t>(slot.column)].push_back(slot.row);
        }
        for (int column = 0; column < c; ++column) {
          const std::vector<int>& r = rows[static_cast<std::size_t>(column)];
          ASSERT_EQ(static_cast<int>(r.size()),
                    layout.column_counts[static_cast<std::size_t>(column)]);
          for (std::size_t k = 1; k < r.size(); ++k) EXPECT_EQ(r[k] - r[k - 1], 2);
          EXPECT_LE(r.front(), 1);
          if (column > 0) {
            EXPECT_EQ(std::abs(r.front() - rows[static_cast<std::size_t>(column - 1)].front()), 1);
          }
        }
        EXPECT_EQ(layout.slots.front().row, 0);

        // Distinct slots, no closer than the documented bound (attained by some pair).
        double closest = std::numeric_limits<double>::infinity();
        for (int u = 0; u < n; ++u) {
          for (int v = u + 1; v < n; ++v) {
            closest = std::min(closest, (offsets.col(u) - offsets.col(v)).norm());
          }
        }
        if (n >= 2) {
          double bound = std::hypot(lateral, h);  // adjacent columns (c >= 2)
          if (c == 1) bound = 2 * h;
          if (*most >= 2) bound = std::min(bound, 2 * h);
          if (c >= 3) bound = std::min(bound, 2 * lateral);
          EXPECT_GE(closest, std::min(lateral, 2 * h) - 1e-12);
          EXPECT_NEAR(closest, bound, 1e-12);
        }
      }
    }
  }
}

TEST(Interlaced, LayoutIsTheDesiredFormationOfFormationError) {
  const InterlacedLayout layout = InterlacedGenerator(paper_options()).layout(7, 3).value();
  const FormationError error(layout.offsets());
  EXPECT_NEAR(error.value(layout.offsets().colwise() + Eigen::Vector2d(3.0, 2.0)), 0.0, 1e-20);
}

TEST(Interlaced, ColumnsForSeveralWidths) {
  // required_width(C) = (C - 1) * 0.5 + 0.19 + 0.2: 0.39, 0.89, 1.39, 1.89, ...
  const InterlacedGenerator generator(paper_options());
  EXPECT_NEAR(generator.required_width(1), 0.39, 1e-12);
  EXPECT_NEAR(generator.required_width(3), 1.39, 1e-12);
  const auto columns = [&](int n, double width) { return generator.fit_columns(n, width).value(); };
  EXPECT_EQ(columns(7, 0.39), 1);
  EXPECT_EQ(columns(7, 0.88), 1);
  EXPECT_EQ(columns(7, 0.89), 2);
  EXPECT_EQ(columns(7, 1.2), 2);
  EXPECT_EQ(columns(7, 1.39), 3);
  EXPECT_EQ(columns(7, 1.8), 3);
  EXPECT_EQ(columns(7, 1.89), 4);
  EXPECT_EQ(columns(7, 5.0), 7);  // capped by the robots
  EXPECT_EQ(columns(7, 1e300), 7);
  EXPECT_EQ(columns(2, 1.39), 2);
  EXPECT_EQ(columns(1, 1.39), 1);
  InterlacedOptions capped = paper_options();
  capped.max_columns = 3;
  EXPECT_EQ(InterlacedGenerator(capped).fit_columns(7, 5.0).value(), 3);
  EXPECT_EQ(InterlacedGenerator(capped).generate(7, 5.0).value().columns, 3);
  // The scenario defaults: lateral 0.6 m, so 3 columns need 1.2 + 0.39 = 1.59 m.
  EXPECT_EQ(InterlacedGenerator().fit_columns(7, 1.58).value(), 2);
  EXPECT_EQ(InterlacedGenerator().fit_columns(7, 1.59).value(), 3);
}

TEST(Interlaced, TooNarrowIsAClearError) {
  const InterlacedGenerator generator(paper_options());
  const Result<int> columns = generator.fit_columns(7, 0.38);
  ASSERT_FALSE(columns.ok());
  EXPECT_EQ(columns.error().code, ErrorCode::kTooNarrow);
  EXPECT_NE(columns.error().message.find("0.38"), std::string::npos) << columns.error().message;
  EXPECT_EQ(generator.generate(7, 0.0).error().code, ErrorCode::kTooNarrow);
  EXPECT_THROW(static_cast<void>(columns.value()), std::logic_error);
}

TEST(Interlaced, BadInputIsAClearError) {
  const InterlacedGenerator generator(paper_options());
  EXPECT_EQ(generator.fit_columns(0, 2.0).error().code, ErrorCode::kNoRobots);
  EXPECT_EQ(generator.layout(0, 1).error().code, ErrorCode::kNoRobots);
  EXPECT_EQ(generator.generate(-3, 2.0).error().code, ErrorCode::kNoRobots);
  for (const double width : {std::nan(""), -1.0, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(generator.fit_columns(7, width).error().code, ErrorCode::kInvalidArgument) << width;
  }
  EXPECT_EQ(generator.layout(7, 0).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(generator.layout(7, 8).error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(generator.length(3, 4).error().code, ErrorCode::kInvalidArgument);

  const auto rejects = [](InterlacedOptions options, const char* name) {
    const std::optional<Error> error = validate(options);
    ASSERT_TRUE(error.has_value()) << name;
    EXPECT_EQ(error->code, ErrorCode::kInvalidArgument);
    EXPECT_NE(error->message.find(name), std::string::npos) << error->message;
    const InterlacedGenerator bad(options);
    EXPECT_EQ(bad.fit_columns(7, 2.0).error(), *error);
    EXPECT_EQ(bad.layout(7, 2).error(), *error);
    EXPECT_EQ(bad.generate(7, 2.0).error(), *error);
  };
  for (const double bad : {0.0, -0.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    InterlacedOptions options = paper_options();
    options.lateral_spacing = bad;
    rejects(options, "lateral_spacing");
    options = paper_options();
    options.longitudinal_spacing = bad;
    rejects(options, "longitudinal_spacing");
    options = paper_options();
    options.robot_width = bad;
    rejects(options, "robot_width");
  }
  InterlacedOptions options = paper_options();
  options.safety_margin = -0.01;
  rejects(options, "safety_margin");
  options.safety_margin = std::nan("");
  rejects(options, "safety_margin");
  options = paper_options();
  options.max_columns = 0;
  rejects(options, "max_columns");
  EXPECT_FALSE(validate(paper_options()).has_value());
  EXPECT_FALSE(validate(InterlacedOptions{}).has_value());
  EXPECT_EQ(to_string(ErrorCode::kTooNarrow), "too_narrow");
}

}  // namespace
}  // namespace react::formation
