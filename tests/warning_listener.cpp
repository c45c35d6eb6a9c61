// The listener of tests/warning_listener.hpp, installed before main() in every test executable:
// at each test's start it clears the process-wide warning tally (libihi/src/warning_tally.hpp,
// which every simulation on every thread adds to); at its end it fails the test for each
// warning raised but not declared, and for each declared with expect_warning() but not raised.
// Last, it removes the test's own folder (test_dir() of tests/support.hpp) unless the test failed.
#include "warning_listener.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "support.hpp"
#include "warning_tally.hpp"

namespace ihi::test {
namespace {

enum class declared { no, allowed, expected };
std::array<declared, warning_kinds> declarations{};

class warning_listener final : public testing::EmptyTestEventListener {
    void OnTestStart(const testing::TestInfo&) override {
        declarations.fill(declared::no);
        detail::reset_warning_tally();
    }
    void OnTestEnd(const testing::TestInfo& info) override {
        const auto tally = detail::warning_tally();
        for (int i = 0; i < warning_kinds; ++i) {
            const auto w = static_cast<warning>(i);
            const auto n = tally[static_cast<std::size_t>(i)];
            const declared d = declarations[static_cast<std::size_t>(i)];
            if (n > 0 && d == declared::no)
                ADD_FAILURE() << "the test's simulations raised warning " << to_string(w) << " " << n
                              << " time(s) (declare it with ihi::test::expect_warning() if it is expected)";
            if (n == 0 && d == declared::expected)
                ADD_FAILURE() << "the test expected warning " << to_string(w) << ", which no simulation raised";
        }
        // After the checks above, whose failures count too.
        end_test_dirs(info.result() != nullptr && info.result()->Failed());
    }
};

// Installed ahead of the default result printer, so that its failures show in the test's
// "[  FAILED  ]" line.
[[maybe_unused]] const bool installed = [] {
    testing::TestEventListeners& ls = testing::UnitTest::GetInstance()->listeners();
    testing::TestEventListener* printer = ls.Release(ls.default_result_printer());
    ls.Append(new warning_listener);
    if (printer) ls.Append(printer);
    return true;
}();

}  // namespace

void expect_warning(warning w) { declarations[static_cast<std::size_t>(w)] = declared::expected; }
void allow_warning(warning w) {
    auto& d = declarations[static_cast<std::size_t>(w)];
    if (d == declared::no) d = declared::allowed;
}

}  // namespace ihi::test
